// The deployed scenarios (deploy/scenarios/) executed step by step with the domains' action
// names, as a server would dispatch a plan for them: the simulator's truth ends in the goal, and
// FORCE SENSING's sensing outcomes come from the hidden truth.

#include <gtest/gtest.h>

#include <cmath>

#include "harness.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

enum Domain : uint32_t { kMobile = 52, kForce = 53 };

std::string scenario(const std::string& name) {
  return std::string(KVP_SCENARIO_DIR) + "/" + name + ".yaml";
}

const msg::ObjectState* object(const msg::WorldState& w, const std::string& id) {
  for (const auto& o : w.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

bool at(const msg::WorldState& w, const std::string& id, double x, double y, double z) {
  const auto* o = object(w, id);
  if (!o) return false;
  for (const auto& kv : o->attributes) {
    if (kv.key == "held_by") return false;
  }
  const auto& p = o->pose.position;
  return std::abs(p.x - x) < 1e-6 && std::abs(p.y - y) < 1e-6 && std::abs(p.z - z) < 1e-6;
}

struct Step {
  msg::Role role;
  std::string action;
  std::vector<std::string> args;
};

}  // namespace

TEST(Scenarios, MobileManipulationStackingThreeRunsToTheGoal) {
  test::StepBench bench(kMobile);
  const auto file = scenario("mobile_manipulation");
  auto sim = test::start_sim(kMobile, file);
  auto base = test::start_agent(kMobile, "robotino1", "base", file, 50);
  auto arm = test::start_agent(kMobile, "robotino1", "arm", file, 50);
  ASSERT_TRUE(sim && base && arm);
  ASSERT_TRUE(bench.wait_for_agent("robotino1", msg::Role::kBase, 20s));
  ASSERT_TRUE(bench.wait_for_agent("robotino1", msg::Role::kArm, 20s));
  const auto B = msg::Role::kBase;
  const auto A = msg::Role::kArm;
  // stacking-03: b3 and b2 off the stack at P0 onto parking places, b1 from T1 to the bottom,
  // then b2 and b3 back on top.
  const std::vector<Step> plan = {
      {B, "moveCloseTo", {"s_b3"}},
      {A, "pickUp", {"b3", "s_b3"}},
      {B, "moveCloseTo", {"p_b3"}},
      {A, "checkFreeSpaceOnTable", {"b3", "p_b3"}},
      {A, "putDown", {"b3", "p_b3"}},
      {B, "moveCloseTo", {"s_b2"}},
      {B, "perceive", {"b2", "s_b2"}},
      {A, "pickUp", {"b2", "s_b2"}},
      {B, "moveCloseTo", {"p_b2"}},
      {A, "putDown", {"b2", "p_b2"}},
      {B, "moveCloseTo", {"s_b1"}},
      {A, "pickUp", {"b1", "s_b1"}},
      {B, "moveCloseTo", {"g_b1"}},
      {A, "putDown", {"b1", "g_b1"}},
      {B, "moveCloseTo", {"p_b2"}},
      {B, "perceive", {"b2", "p_b2"}},
      {A, "pickUp", {"b2", "p_b2"}},
      {B, "moveCloseTo", {"g_b2"}},
      {A, "checkFreeSpaceOnObject", {"b2", "g_b2", "g_b1", "b1"}},
      {A, "putDown", {"b2", "g_b2"}},
      {B, "moveCloseTo", {"p_b3"}},
      {A, "pickUp", {"b3", "p_b3"}},
      {B, "moveCloseTo", {"g_b3"}},
      {A, "putDown", {"b3", "g_b3"}},
  };
  uint64_t id = 100;
  for (const auto& s : plan) {
    ASSERT_TRUE(bench.send(bench.command("robotino1", s.role, ++id, s.action, s.args)));
    const auto rs = bench.results_until_final(id, 20s);
    ASSERT_FALSE(rs.empty()) << s.action;
    ASSERT_EQ(rs.back().state, msg::StepState::kSucceeded) << s.action << ": " << rs.back().reason;
  }
  const auto goal = [](const msg::WorldState& w) {
    return at(w, "b1", 1.0, 0.0, 0.125) && at(w, "b2", 1.0, 0.0, 0.175) &&
           at(w, "b3", 1.0, 0.0, 0.225);
  };
  EXPECT_TRUE(bench.world_until("simulator", goal, 5s));
}

TEST(Scenarios, ForceSensingBranchesOnTheHiddenTruth) {
  test::StepBench bench(kForce);
  const auto file = scenario("force_sensing");
  auto sim = test::start_sim(kForce, file);
  auto arm = test::start_agent(kForce, "lwr1", "arm", file, 50);
  auto force = test::start_agent(kForce, "lwr1", "force", file, 50);
  ASSERT_TRUE(sim && arm && force);
  ASSERT_TRUE(bench.wait_for_agent("lwr1", msg::Role::kArm, 20s));
  ASSERT_TRUE(bench.wait_for_agent("lwr1", msg::Role::kForceSensor, 20s));
  // The observable world does not say which containers are spillable.
  const auto observable = bench.world_until(
      "simulator", [](const msg::WorldState& w) { return object(w, "c1") != nullptr; }, 10s);
  ASSERT_TRUE(observable);
  for (const auto& kv : object(*observable, "c1")->attributes) EXPECT_NE(kv.key, "spillable");

  uint64_t id = 200;
  const auto run = [&](msg::Role role, const std::string& action,
                       std::vector<std::string> args) -> std::optional<msg::StepResult> {
    if (!bench.send(bench.command("lwr1", role, ++id, action, std::move(args)))) return {};
    const auto rs = bench.results_until_final(id, 20s);
    if (rs.empty() || rs.back().state != msg::StepState::kSucceeded) {
      ADD_FAILURE() << action << ": " << (rs.empty() ? "no result" : rs.back().reason);
      return {};
    }
    return rs.back();
  };
  std::map<std::string, bool> sensed;
  for (const std::string c : {"c1", "c2", "c3"}) {
    ASSERT_TRUE(run(msg::Role::kArm, "grasp", {c, "source"}));
    const auto lifted = run(msg::Role::kForceSensor, "lift", {c, "source"});
    ASSERT_TRUE(lifted);
    ASSERT_EQ(lifted->outcome.kind, msg::OutcomeKind::kBool);
    sensed[c] = lifted->outcome.flag;
    // The branch the plan would take on this outcome.
    ASSERT_TRUE(run(msg::Role::kArm, lifted->outcome.flag ? "transferUpright" : "transferFast",
                    {c, "source", "target"}));
    ASSERT_TRUE(run(msg::Role::kArm, "putDown", {c, "target"}));
  }
  // The truth of deploy/scenarios/force_sensing.yaml: c1 and c3 spillable, c2 not.
  EXPECT_EQ(sensed, (std::map<std::string, bool>{{"c1", true}, {"c2", false}, {"c3", true}}));
  const auto done = [](const msg::WorldState& w) {
    return at(w, "c1", 0.6, 0.4, 0.8) && at(w, "c2", 0.6, 0.4, 0.8) && at(w, "c3", 0.6, 0.4, 0.8);
  };
  EXPECT_TRUE(bench.world_until("simulator", done, 5s));
}
