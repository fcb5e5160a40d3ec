// Unit tests of the simulation (no DDS): scenarios, effects, the simulator's world and the
// simulated backend over an in-memory truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <thread>

#include "drivers/sim/effects.h"
#include "drivers/sim/scenario.h"
#include "drivers/sim/sim_backend.h"
#include "drivers/sim/world.h"

using namespace kvp;
using namespace kvp::drivers::sim;
using namespace std::chrono_literals;
using drivers::StepOutcome;
using drivers::StepRequest;

namespace {

std::string scenario_dir() { return KVP_SCENARIO_DIR; }

Scenario test_world() { return load_scenario(KVP_TEST_SCENARIO).value(); }

const msg::ObjectState* object(const msg::WorldState& w, const std::string& id) {
  for (const auto& o : w.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

// The simulator's world behind an in-memory link: reports merge at once.
class MemoryLink : public TruthLink {
 public:
  explicit MemoryLink(const Scenario& s) : world_(s) {}
  std::optional<msg::WorldState> truth(std::chrono::milliseconds) override {
    if (!available) return std::nullopt;
    return world_.truth();
  }
  Reported report(const msg::WorldState& changes, std::chrono::milliseconds) override {
    msg::WorldState r = changes;
    r.source_id = "agent/test";
    r.sequence_number = ++sequence_;
    world_.merge(r);
    ++reports;
    return {msg::WorldDependency{r.source_id, r.sequence_number},
            reflects(world_.truth(), changes)};
  }
  std::vector<msg::WorldDependency> wait_for(const std::vector<msg::WorldDependency>& deps,
                                             std::chrono::milliseconds) override {
    std::vector<msg::WorldDependency> missing;
    const auto t = world_.truth();
    for (const auto& d : deps) {
      const bool seen = std::any_of(t.includes.begin(), t.includes.end(), [&](const auto& i) {
        return i.source_id == d.source_id && i.sequence_number >= d.sequence_number;
      });
      if (!seen) missing.push_back(d);
    }
    return missing;
  }
  World world_;
  bool available = true;
  int reports = 0;

 private:
  uint64_t sequence_ = 0;
};

StepRequest step(const std::string& action, std::vector<std::string> args) {
  StepRequest s;
  s.command_id = 1;
  s.request_id = "q";
  s.action = action;
  s.arguments = std::move(args);
  return s;
}

}  // namespace

TEST(Scenario, TheDeployedScenariosLoad) {
  for (const char* name : {"mobile_manipulation", "mobile_manipulation_faulty", "force_sensing"}) {
    auto s = load_scenario(scenario_dir() + "/" + name + ".yaml");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->name, name);
    EXPECT_FALSE(s->objects.empty());
    EXPECT_EQ(s->robots.size(), 1u);
  }
}

TEST(Scenario, ForceSensingHasASpillableAndANonSpillableContainer) {
  auto s = load_scenario(scenario_dir() + "/force_sensing.yaml").value();
  int spillable = 0, not_spillable = 0;
  for (const auto& o : s.objects) {
    for (const auto& kv : o.hidden) {
      if (kv.key == "spillable") (parse_bool(kv.value).value() ? spillable : not_spillable)++;
    }
  }
  EXPECT_GE(spillable, 1);
  EXPECT_GE(not_spillable, 1);
  EXPECT_EQ(s.objects.size(), 3u);
  ASSERT_TRUE(s.actions.contains("lift"));
  EXPECT_TRUE(s.actions.at("lift").senses());
}

TEST(Scenario, MobileManipulationHasThreeBlocksAndTheDomainsActions) {
  auto s = load_scenario(scenario_dir() + "/mobile_manipulation.yaml").value();
  EXPECT_EQ(s.objects.size(), 3u);
  for (const char* a : {"moveCloseTo", "pickUp", "putDown", "perceive"}) {
    EXPECT_TRUE(s.actions.contains(a)) << a;
  }
  EXPECT_EQ(s.actions_of(msg::Role::kBase), (std::vector<std::string>{"moveCloseTo", "perceive"}));
  auto faulty = load_scenario(scenario_dir() + "/mobile_manipulation_faulty.yaml").value();
  ASSERT_EQ(faulty.faults.size(), 1u);
  EXPECT_EQ(faulty.faults[0].action, "pickUp");
  EXPECT_EQ(faulty.faults[0].execution, 1u);
  auto displaced = load_scenario(scenario_dir() + "/force_sensing_displaced.yaml").value();
  ASSERT_EQ(displaced.faults.size(), 1u);
  EXPECT_EQ(displaced.faults[0].displace, "c2");
  EXPECT_EQ(displaced.faults[0].to, "target");
  // A displacement travels through the truth like any fault.
  const auto back = fault_from_object(fault_to_object(displaced.faults[0], 0));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, displaced.faults[0]);
}

TEST(Scenario, ErrorsNameTheField) {
  // Every error names the position ("t.yaml:LINE:COLUMN: "); compared here without it.
  const auto error = [](const std::string& yaml) {
    auto s = parse_scenario(yaml, "t.yaml");
    if (s) return std::string("(parsed)");
    static const std::regex position(R"(^t\.yaml:[0-9]+:[0-9]+: )");
    EXPECT_TRUE(std::regex_search(s.error().message, position)) << s.error().message;
    return std::regex_replace(s.error().message, position, "t.yaml: ");
  };
  EXPECT_EQ(error("actions: {a: {role: base, effect: teleport}}"),
            "t.yaml: actions.a.effect: expected none, move_base, pick, place, lift, transfer, "
            "sense_bool, sense_value or observe");
  EXPECT_EQ(error("actions: {a: {role: wheel, effect: none}}"),
            "t.yaml: actions.a.role: expected base, arm or force_sensor");
  EXPECT_EQ(error("actions: {a: {role: arm, effect: pick}}"),
            "t.yaml: actions.a: this effect needs 'object_arg'");
  EXPECT_EQ(error("actions: {a: {role: arm, effect: sense_bool, object_arg: 0}}"),
            "t.yaml: actions.a: a sensing effect needs 'attribute'");
  EXPECT_EQ(error("faults: [{action: b}]"), "t.yaml: faults[0].action: 'b' is not in actions");
  EXPECT_EQ(error("actions: {a: {role: arm, effect: none}}\n"
                  "faults: [{action: a, displace: o, to: nowhere}]"),
            "t.yaml: faults[0].to: unknown location 'nowhere'");
  EXPECT_EQ(error("objects: [{id: o, at: nowhere}]"),
            "t.yaml: objects[0].at: unknown location 'nowhere'");
  EXPECT_EQ(error("objects: [{id: o, pose: [1, 2]}]"),
            "t.yaml: objects[0].pose: expected 3 or 7 numbers");
  EXPECT_NE(error("objects: [{id: o, pose: [1, 2, x]}]").find("t.yaml:"), std::string::npos);
  EXPECT_EQ(error("[1, 2]"), "t.yaml: scenario: expected a map at the top level");
  EXPECT_EQ(error("actions: {a: {role: arm, effect: none}}\n"
                  "robots: [{id: r1}]\n"
                  "faults: [{action: a, robot: r9}]"),
            "t.yaml: faults[0].robot: 'r9' is not in robots");
  EXPECT_EQ(error("objetcs: []"),
            "t.yaml: unknown key 'objetcs' in the top level (did you mean 'objects'?); allowed: "
            "name, locations, objects, robots, actions, faults");
  EXPECT_FALSE(load_scenario("/nonexistent.yaml"));
}

TEST(World, TheObservableWorldHasNoHiddenAttributesNorFaults) {
  World world(test_world());
  const auto seen = world.observable();
  const auto truth = world.truth();
  EXPECT_EQ(seen.source_id, "simulator");
  EXPECT_EQ(truth.source_id, "simulator/truth");
  const auto* full_seen = object(seen, "cup_full");
  const auto* full_truth = object(truth, "cup_full");
  ASSERT_TRUE(full_seen && full_truth);
  EXPECT_EQ(find_attribute(*full_seen, "spillable"), nullptr);
  ASSERT_NE(find_attribute(*full_truth, "spillable"), nullptr);
  EXPECT_EQ(*find_attribute(*full_truth, "spillable"), "true");
  ASSERT_NE(object(truth, "fault/0"), nullptr);
  EXPECT_EQ(object(seen, "fault/0"), nullptr);
  const auto f = fault_from_object(*object(truth, "fault/0"));
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, test_world().faults[0]);
}

TEST(World, MergesReportsInOrderAndCarriesHeldObjectsWithTheBase) {
  World world(test_world());
  msg::WorldState pick;
  pick.source_id = "agent/r1/arm";
  pick.sequence_number = 1;
  msg::ObjectState held;
  held.id = "cup_empty";
  held.pose.position = {1.2, 0, 0};
  held.attributes = {{kHeldBy, "r1"}};
  pick.objects = {held};
  const auto before = world.sequence();
  EXPECT_TRUE(world.merge(pick));
  EXPECT_GT(world.sequence(), before);
  EXPECT_FALSE(world.merge(pick));  // the same sequence number again: ignored
  msg::WorldState move;
  move.source_id = "agent/r1/base";
  move.sequence_number = 1;
  msg::RobotState r;
  r.id = "r1";
  r.base_pose = {1, 1, M_PI / 2};
  move.robots = {r};
  EXPECT_TRUE(world.merge(move));
  const auto truth = world.truth();  // object() points into it
  const auto* cup = object(truth, "cup_empty");
  ASSERT_TRUE(cup);
  // (1.2, 0) relative to a base at the origin, rotated a quarter turn and moved to (1, 1).
  EXPECT_NEAR(cup->pose.position.x, 1.0, 1e-9);
  EXPECT_NEAR(cup->pose.position.y, 2.2, 1e-9);
  EXPECT_NEAR(cup->pose.orientation.z, std::sin(M_PI / 4), 1e-9);
  // Not held: stays.
  EXPECT_NEAR(object(world.truth(), "cup_full")->pose.position.x, 1.0, 1e-9);
  // An observable attribute: held_by is visible to everyone.
  EXPECT_NE(find_attribute(*object(world.observable(), "cup_empty"), kHeldBy), nullptr);
}

TEST(Effects, MoveBaseStandsOffTheLocationAlongItsYaw) {
  const auto s = test_world();
  World world(s);
  const auto e = compute_effects(s.actions.at("move"), {"l2"}, world.truth(), "r1");
  ASSERT_EQ(e.outcome.status, StepOutcome::Status::kSucceeded) << e.outcome.reason;
  ASSERT_EQ(e.changes.robots.size(), 1u);
  EXPECT_NEAR(e.changes.robots[0].base_pose.x, 3.0, 1e-9);
  EXPECT_NEAR(e.changes.robots[0].base_pose.y, 1.5, 1e-9);
  EXPECT_NEAR(e.changes.robots[0].base_pose.theta, M_PI / 2, 1e-9);
  // A commanded base trajectory's last point wins.
  const auto t = compute_effects(s.actions.at("move"), {"l2"}, world.truth(), "r1",
                                 {{0.0, {0, 0, 0}}, {2.0, {2.5, 1.0, 0.3}}});
  EXPECT_EQ(t.changes.robots[0].base_pose, (msg::Pose2D{2.5, 1.0, 0.3}));
}

TEST(Effects, FailuresSayWhy) {
  const auto s = test_world();
  World world(s);
  const auto reason = [&](const std::string& action, std::vector<std::string> args) {
    return compute_effects(s.actions.at(action), args, world.truth(), "r1").outcome.reason;
  };
  EXPECT_EQ(reason("move", {"l9"}), "no location 'l9' in the world");
  EXPECT_EQ(reason("move", {}), "move: expected at least 1 arguments, got 0");
  EXPECT_EQ(reason("pick", {"mug"}), "no object 'mug' in the world");
  EXPECT_EQ(reason("place", {"cup_full", "shelf"}),
            "cannot place 'cup_full': it is not in the hand of r1");
  EXPECT_EQ(compute_effects(s.actions.at("move"), {"l1"}, world.truth(), "r2").outcome.reason,
            "no robot 'r2' in the world");
}

TEST(Effects, SensingReadsTheTruth) {
  const auto s = test_world();
  World world(s);
  auto e = compute_effects(s.actions.at("sense"), {"cup_full"}, world.truth(), "r1");
  EXPECT_EQ(e.outcome.outcome, (msg::Outcome{msg::OutcomeKind::kBool, true, ""}));
  e = compute_effects(s.actions.at("sense"), {"cup_empty"}, world.truth(), "r1");
  EXPECT_EQ(e.outcome.outcome, (msg::Outcome{msg::OutcomeKind::kBool, false, ""}));
  e = compute_effects(s.actions.at("weigh"), {"cup_full"}, world.truth(), "r1");
  EXPECT_EQ(e.outcome.outcome, (msg::Outcome{msg::OutcomeKind::kValue, false, "0.4"}));
  // The observable world has no such attribute: sensing on it fails.
  e = compute_effects(s.actions.at("sense"), {"cup_full"}, world.observable(), "r1");
  EXPECT_EQ(e.outcome.status, StepOutcome::Status::kFailed);
  EXPECT_EQ(e.outcome.reason, "'cup_full' has no attribute 'spillable' to sense");
}

TEST(Effects, InterpolateTakesTheShortWayRound) {
  const auto p = interpolate({0, 0, 3.0}, {2, 4, -3.0}, 0.5);
  EXPECT_NEAR(p.x, 1, 1e-12);
  EXPECT_NEAR(p.y, 2, 1e-12);
  EXPECT_NEAR(std::abs(p.theta), M_PI, 1e-9);
}

TEST(SimBackend, RunsInSimulatedTimeWithProgress) {
  const auto s = test_world();
  MemoryLink link(s);
  SimBackend base({.robot_id = "r1", .role = msg::Role::kBase, .speed = 10}, s, link);
  EXPECT_EQ(base.actions(), (std::vector<std::string>{"longMove", "move", "noop"}));
  std::vector<float> progress;
  const auto start = std::chrono::steady_clock::now();
  std::stop_source stop;
  const auto out = base.execute(
      step("move", {"l1"}), [&](float p) { progress.push_back(p); }, stop.get_token());
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(out.status, StepOutcome::Status::kSucceeded) << out.reason;
  EXPECT_GE(took, 0.19);  // 2 simulated seconds at speed 10
  EXPECT_LT(took, 1.0);
  ASSERT_GE(progress.size(), 3u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  EXPECT_EQ(link.reports, 1);
  // A trajectory's duration takes precedence over the action's.
  StepRequest timed = step("move", {"l1"});
  timed.motion.base = {{0.0, {0, 0, 0}}, {0.5, {0.5, 0, 0}}};
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(base.execute(
                    timed, [](float) {}, stop.get_token())
                .status,
            StepOutcome::Status::kSucceeded);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.15);
}

TEST(SimBackend, StopsPromptly) {
  const auto s = test_world();
  MemoryLink link(s);
  SimBackend base({.robot_id = "r1", .role = msg::Role::kBase, .speed = 1}, s, link);
  std::stop_source stop;
  std::jthread stopper([&] {
    std::this_thread::sleep_for(200ms);
    stop.request_stop();
  });
  const auto start = std::chrono::steady_clock::now();
  const auto out = base.execute(
      step("longMove", {"l1"}), [](float) {}, stop.get_token());
  EXPECT_EQ(out.status, StepOutcome::Status::kCanceled);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
  // The base stopped part of the way: reported.
  EXPECT_EQ(link.reports, 1);
  const auto truth = link.world_.truth();
  const auto& r = truth.robots[0];
  EXPECT_GT(r.base_pose.x, 0.0);
  EXPECT_LT(r.base_pose.x, 0.1);
}

TEST(SimBackend, FaultsStrikeTheirExecutionOnly) {
  const auto s = test_world();
  MemoryLink link(s);
  SimBackend arm({.robot_id = "r1", .role = msg::Role::kArm, .speed = 20}, s, link);
  std::stop_source stop;
  float last = 0;
  auto out = arm.execute(
      step("faulty", {}), [&](float p) { last = p; }, stop.get_token());
  EXPECT_EQ(out.status, StepOutcome::Status::kFailed);
  EXPECT_EQ(out.reason, "injected fault: test fault: motor overcurrent");
  EXPECT_NEAR(last, 0.5, 0.1);
  out = arm.execute(
      step("faulty", {}), [](float) {}, stop.get_token());
  EXPECT_EQ(out.status, StepOutcome::Status::kSucceeded) << out.reason;
}

TEST(SimBackend, FailsWithoutATruthUnlessTheActionNeedsNone) {
  const auto s = test_world();
  MemoryLink link(s);
  link.available = false;
  SimBackend base({.robot_id = "r1", .role = msg::Role::kBase, .speed = 20}, s, link);
  std::stop_source stop;
  auto out = base.execute(
      step("move", {"l1"}), [](float) {}, stop.get_token());
  EXPECT_EQ(out.status, StepOutcome::Status::kFailed);
  EXPECT_NE(out.reason.find("no ground truth"), std::string::npos);
  out = base.execute(
      step("noop", {}), [](float) {}, stop.get_token());
  EXPECT_EQ(out.status, StepOutcome::Status::kSucceeded);
}

TEST(SimBackend, TheArmEndsWhereItsTrajectoryEnds) {
  const auto s = test_world();
  MemoryLink link(s);
  SimBackend arm({.robot_id = "r1", .role = msg::Role::kArm, .speed = 50}, s, link);
  StepRequest pick = step("pick", {"cup_full"});
  pick.motion.joints.joint_names = {"j1", "j3"};
  pick.motion.joints.points = {{0.0, {0.0, 0.0}, {}}, {0.5, {1.0, -0.25}, {}}};
  std::stop_source stop;
  ASSERT_EQ(arm.execute(
                   pick, [](float) {}, stop.get_token())
                .status,
            StepOutcome::Status::kSucceeded);
  const auto truth = link.world_.truth();
  const auto& r = truth.robots[0];
  EXPECT_EQ(r.joint_names, (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_EQ(r.joint_positions, (std::vector<double>{1.0, 0.5, -0.25}));
  EXPECT_EQ(r.base_pose, (msg::Pose2D{0, 0, 0}));  // the arm does not move the base
  EXPECT_EQ(*find_attribute(*object(truth, "cup_full"), kHeldBy), "r1");
}
