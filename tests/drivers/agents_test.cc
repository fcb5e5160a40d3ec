// Integration tests of the agents and the simulator: real kvp-sim and kvp-agent processes over
// loopback DDS, driven by StepCommands written from the test (the server's side of the
// protocol, idl/README.md "A step").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "harness.h"

using namespace kvp;
using namespace std::chrono_literals;
using test::StepBench;
using test::take_all;

namespace {

// One DDS domain per test (40..59), so ctest may run them in parallel.
enum Domain : uint32_t {
  kSucceeds = 40,
  kRepeated = 41,
  kStop = 42,
  kReject = 43,
  kSensing = 44,
  kFault = 45,
  kLiveliness = 46,
  kShutdown = 47,
  kPickPlace = 48,
  kHidden = 49,
};

constexpr auto kBase = msg::Role::kBase;
constexpr auto kArm = msg::Role::kArm;
constexpr auto kForce = msg::Role::kForceSensor;

std::vector<msg::StepState> states(const std::vector<msg::StepResult>& rs) {
  std::vector<msg::StepState> out;
  for (const auto& r : rs) out.push_back(r.state);
  return out;
}

long count(const std::vector<msg::StepResult>& rs, msg::StepState s) {
  return std::count_if(rs.begin(), rs.end(), [&](const auto& r) { return r.state == s; });
}

const msg::RobotState* robot(const msg::WorldState& w, const std::string& id) {
  for (const auto& r : w.robots) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

const msg::ObjectState* object(const msg::WorldState& w, const std::string& id) {
  for (const auto& o : w.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

// Makes sure the arm agent has the simulator's truth before a test relies on a fault in it: an
// action without effects (like `faulty`) does not wait for the truth, so right after start-up
// it could run before the truth, and its faults, arrived. A pick of an object the world does
// not have needs the truth and fails without changing anything.
void wait_for_truth_at_arm(StepBench& bench, uint64_t id) {
  ASSERT_TRUE(bench.send(bench.command("r1", kArm, id, "pick", {"no_such_object"})));
  const auto rs = bench.results_until_final(id, 20s);
  ASSERT_FALSE(rs.empty());
  ASSERT_NE(rs.back().reason.find("no_such_object"), std::string::npos) << rs.back().reason;
}

bool has_attribute(const msg::ObjectState& o, const std::string& key) {
  return std::any_of(o.attributes.begin(), o.attributes.end(),
                     [&](const auto& kv) { return kv.key == key; });
}

}  // namespace

TEST(Agents, AStepRunsAndSucceedsWithProgressAndChangesTheWorld) {
  StepBench bench(kSucceeds);
  auto sim = test::start_sim(kSucceeds, test::test_scenario());
  ASSERT_TRUE(sim);
  // move lasts 2 simulated seconds: 0.5 s at speed 4, i.e. about 2.5 heartbeat periods.
  auto agent = test::start_agent(kSucceeds, "r1", "base", test::test_scenario(), 4.0);
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kBase, 20s));
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 7, "move", {"l2"})));
  const auto rs = bench.results_until_final(7, 20s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.front().state, msg::StepState::kAccepted);
  EXPECT_EQ(rs.back().state, msg::StepState::kSucceeded) << rs.back().reason;
  EXPECT_FLOAT_EQ(rs.back().progress, 1.0f);
  EXPECT_GE(count(rs, msg::StepState::kRunning), 2);
  float last = 0;
  for (const auto& r : rs) {
    EXPECT_EQ(r.request_id, "test-request");
    EXPECT_EQ(r.step_id, 7u);
    if (r.state == msg::StepState::kRunning) {
      EXPECT_GE(r.progress, last);
      last = r.progress;
    }
  }
  // l2 is at (3, 2) facing +y: the base stands 0.5 m before it, at (3, 1.5), theta pi/2.
  const auto at_goal = [](const msg::WorldState& w) {
    const auto* r = robot(w, "r1");
    return r && std::abs(r->base_pose.x - 3.0) < 1e-6 && std::abs(r->base_pose.y - 1.5) < 1e-6;
  };
  auto world = bench.world_until("simulator", at_goal, 5s);
  ASSERT_TRUE(world) << "the simulator's world does not show the base at l2";
  EXPECT_NEAR(robot(*world, "r1")->base_pose.theta, M_PI / 2, 1e-6);
}

TEST(Agents, ARepeatedCommandIdIsNotExecutedTwice) {
  StepBench bench(kRepeated);
  auto sim = test::start_sim(kRepeated, test::test_scenario());
  ASSERT_TRUE(sim);
  auto agent = test::start_agent(kRepeated, "r1", "arm", test::test_scenario(), 4.0);
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kArm, 20s));
  wait_for_truth_at_arm(bench, 4);
  // `faulty` fails on its first execution only: if command 5 ran again it would succeed.
  const auto c = bench.command("r1", kArm, 5, "faulty");
  ASSERT_TRUE(bench.send(c));
  ASSERT_TRUE(bench.send(c));  // delivered twice while running: still one execution
  auto first = bench.results_until_final(5, 20s);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.back().state, msg::StepState::kFailed);
  EXPECT_EQ(count(first, msg::StepState::kAccepted), 1);

  ASSERT_TRUE(bench.send(c));  // re-sent after the end: the latest result again, nothing runs
  const auto again = bench.results_for(5, 1500ms);
  ASSERT_FALSE(again.empty());
  for (const auto& r : again) {
    EXPECT_EQ(r.state, msg::StepState::kFailed) << "command 5 was executed again";
    EXPECT_EQ(r.reason, first.back().reason);
  }
  // A new command id does run (and, being the second execution, succeeds).
  ASSERT_TRUE(bench.send(bench.command("r1", kArm, 6, "faulty")));
  const auto second = bench.results_until_final(6, 20s);
  ASSERT_FALSE(second.empty());
  EXPECT_EQ(second.back().state, msg::StepState::kSucceeded) << second.back().reason;
}

TEST(Agents, StopCancelsARunningMotionAndTheBaseStaysWhereItStopped) {
  StepBench bench(kStop);
  auto sim = test::start_sim(kStop, test::test_scenario());
  ASSERT_TRUE(sim);
  auto agent = test::start_agent(kStop, "r1", "base", test::test_scenario(), 4.0);
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kBase, 20s));
  // longMove: 120 simulated seconds, 30 s of wall time at speed 4.
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 11, "longMove", {"l2"})));
  ASSERT_FALSE(bench.results_until(11, msg::StepState::kRunning, 10s).empty());
  std::this_thread::sleep_for(1s);
  const auto stop_sent = std::chrono::steady_clock::now();
  ASSERT_TRUE(bench.stop("r1", kBase, 11));
  const auto rs = bench.results_until_final(11, 10s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kCanceled) << rs.back().reason;
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - stop_sent).count();
  EXPECT_LT(took, 2.0) << "the stop took " << took << " s";
  EXPECT_LT(rs.back().progress, 0.5f);
  // Part of the way from (0, 0) towards (3, 1.5), not at either end.
  const auto moved_partly = [](const msg::WorldState& w) {
    const auto* r = robot(w, "r1");
    return r && r->base_pose.x > 0.01 && r->base_pose.x < 2.9;
  };
  EXPECT_TRUE(bench.world_until("simulator", moved_partly, 5s));
  // The agent is idle again and takes the next command.
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 12, "noop")));
  const auto next = bench.results_until_final(12, 10s);
  ASSERT_FALSE(next.empty());
  EXPECT_EQ(next.back().state, msg::StepState::kSucceeded);
}

TEST(Agents, RejectsAnUnknownActionAndACommandWhileBusy) {
  StepBench bench(kReject);
  auto agent = test::start_agent(kReject, "r1", "base", test::test_scenario(), 4.0,
                                 {"--truth-timeout", "5"});
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kBase, 20s));
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 1, "fly", {"l1"})));
  auto rs = bench.results_until_final(1, 10s);
  ASSERT_EQ(states(rs), std::vector{msg::StepState::kRejected});
  EXPECT_NE(rs.back().reason.find("unknown action 'fly'"), std::string::npos) << rs.back().reason;

  // An arm action is unknown to the base agent too.
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 2, "pick", {"cup_full"})));
  rs = bench.results_until_final(2, 10s);
  ASSERT_EQ(states(rs), std::vector{msg::StepState::kRejected});

  // noop needs no simulator; `longMove` needs one, and without it waits for the truth for 5 s,
  // which keeps the agent busy long enough.
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 3, "longMove", {"l1"})));
  ASSERT_FALSE(bench.results_until(3, msg::StepState::kRunning, 10s).empty());
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 4, "noop")));
  rs = bench.results_until_final(4, 10s);
  ASSERT_EQ(states(rs), std::vector{msg::StepState::kRejected});
  EXPECT_NE(rs.back().reason.find("busy with command 3"), std::string::npos) << rs.back().reason;
  // Without a simulator, the step that needs the truth fails, saying why.
  rs = bench.results_until_final(3, 15s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kFailed);
  EXPECT_NE(rs.back().reason.find("no ground truth"), std::string::npos) << rs.back().reason;
}

TEST(Agents, ASensingStepReturnsTheTruthsValue) {
  StepBench bench(kSensing);
  auto sim = test::start_sim(kSensing, test::test_scenario());
  ASSERT_TRUE(sim);
  auto agent = test::start_agent(kSensing, "r1", "force", test::test_scenario(), 4.0);
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kForce, 20s));
  const struct {
    uint64_t id;
    std::string action, object;
    msg::Outcome expected;
  } cases[] = {
      {1, "sense", "cup_full", {msg::OutcomeKind::kBool, true, ""}},
      {2, "sense", "cup_empty", {msg::OutcomeKind::kBool, false, ""}},
      {3, "weigh", "cup_empty", {msg::OutcomeKind::kValue, false, "0.1"}},
  };
  for (const auto& c : cases) {
    ASSERT_TRUE(bench.send(bench.command("r1", kForce, c.id, c.action, {c.object})));
    const auto rs = bench.results_until_final(c.id, 20s);
    ASSERT_FALSE(rs.empty());
    EXPECT_EQ(rs.back().state, msg::StepState::kSucceeded) << rs.back().reason;
    EXPECT_EQ(rs.back().outcome, c.expected) << c.action << " " << c.object;
  }
  // A missing object fails with a reason.
  ASSERT_TRUE(bench.send(bench.command("r1", kForce, 4, "sense", {"cup_gone"})));
  const auto rs = bench.results_until_final(4, 20s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kFailed);
  EXPECT_NE(rs.back().reason.find("cup_gone"), std::string::npos);
}

TEST(Agents, AnInjectedFaultMakesTheStepFailWithItsReason) {
  StepBench bench(kFault);
  auto sim = test::start_sim(kFault, test::test_scenario());
  ASSERT_TRUE(sim);
  auto agent = test::start_agent(kFault, "r1", "arm", test::test_scenario(), 4.0);
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kArm, 20s));
  wait_for_truth_at_arm(bench, 20);
  ASSERT_TRUE(bench.send(bench.command("r1", kArm, 21, "faulty")));
  const auto rs = bench.results_until_final(21, 20s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kFailed);
  EXPECT_EQ(rs.back().reason, "injected fault: test fault: motor overcurrent");
  EXPECT_NEAR(rs.back().progress, 0.5, 0.2);  // the fault strikes half way
}

TEST(Agents, PickAndPlaceChangeTheTruthAndTheObservableWorld) {
  StepBench bench(kPickPlace);
  auto sim = test::start_sim(kPickPlace, test::test_scenario());
  ASSERT_TRUE(sim);
  auto arm = test::start_agent(kPickPlace, "r1", "arm", test::test_scenario(), 4.0);
  auto base = test::start_agent(kPickPlace, "r1", "base", test::test_scenario(), 4.0);
  ASSERT_TRUE(arm && base);
  ASSERT_TRUE(bench.wait_for_agent("r1", kArm, 20s));
  ASSERT_TRUE(bench.wait_for_agent("r1", kBase, 20s));
  const auto succeed = [&](msg::Role role, uint64_t id, const std::string& action,
                           std::vector<std::string> args) {
    EXPECT_TRUE(bench.send(bench.command("r1", role, id, action, std::move(args))));
    const auto rs = bench.results_until_final(id, 20s);
    return !rs.empty() && rs.back().state == msg::StepState::kSucceeded;
  };
  ASSERT_TRUE(succeed(kArm, 1, "pick", {"cup_empty"}));
  // The hand is full now: a second pick fails with a reason.
  ASSERT_TRUE(bench.send(bench.command("r1", kArm, 2, "pick", {"cup_full"})));
  auto rs = bench.results_until_final(2, 20s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kFailed);
  EXPECT_NE(rs.back().reason.find("holds 'cup_empty'"), std::string::npos) << rs.back().reason;
  // The held cup moves with the base: from (1.2, 0, 0) with the base at (0, 0, 0) to the base at
  // (3, 1.5, pi/2): (3, 2.7, 0).
  ASSERT_TRUE(succeed(kBase, 3, "move", {"l2"}));
  const auto carried = [](const msg::WorldState& w) {
    const auto* o = object(w, "cup_empty");
    return o && std::abs(o->pose.position.x - 3.0) < 1e-6 &&
           std::abs(o->pose.position.y - 2.7) < 1e-6;
  };
  EXPECT_TRUE(bench.world_until("simulator/truth", carried, 5s));
  ASSERT_TRUE(succeed(kArm, 4, "place", {"cup_empty", "shelf"}));
  const auto placed = [](const msg::WorldState& w) {
    const auto* o = object(w, "cup_empty");
    return o && std::abs(o->pose.position.x - 2.0) < 1e-6 &&
           std::abs(o->pose.position.z - 0.8) < 1e-6 && !has_attribute(*o, "held_by");
  };
  EXPECT_TRUE(bench.world_until("simulator", placed, 5s));
}

TEST(Agents, TheObservableWorldHidesWhatOnlySensingReveals) {
  StepBench bench(kHidden);
  auto sim = test::start_sim(kHidden, test::test_scenario());
  ASSERT_TRUE(sim);
  const auto any = [](const msg::WorldState&) { return true; };
  auto observable = bench.world_until("simulator", any, 10s);
  auto truth = bench.world_until("simulator/truth", any, 10s);
  ASSERT_TRUE(observable && truth);
  const auto* seen = object(*observable, "cup_empty");
  const auto* real = object(*truth, "cup_empty");
  ASSERT_TRUE(seen && real);
  EXPECT_TRUE(has_attribute(*seen, "color"));
  EXPECT_FALSE(has_attribute(*seen, "spillable"));
  EXPECT_FALSE(has_attribute(*seen, "weight"));
  EXPECT_TRUE(has_attribute(*real, "spillable"));
  EXPECT_TRUE(has_attribute(*real, "weight"));
  // The faults are in the truth only.
  const auto faults = [](const msg::WorldState& w) {
    return std::count_if(w.objects.begin(), w.objects.end(),
                         [](const auto& o) { return o.type == "kvp.fault"; });
  };
  EXPECT_EQ(faults(*observable), 0);
  EXPECT_EQ(faults(*truth), 1);
  // SIGTERM: the simulator shuts down cleanly (exit status 0).
  sim->kill(SIGTERM);
  EXPECT_EQ(sim->wait(10s), 0);
}

TEST(Agents, HeartbeatLivelinessIsLostWhenTheAgentIsKilled) {
  StepBench bench(kLiveliness);
  auto agent = test::start_agent(kLiveliness, "r1", "arm", test::test_scenario());
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kArm, 20s));
  // Heartbeats come every kHeartbeatPeriod: count them over 1 s.
  (void)bench.status().take();
  int beats = 0;
  msg::AgentStatus last;
  const auto end = std::chrono::steady_clock::now() + 1s;
  while (std::chrono::steady_clock::now() < end) {
    for (auto& s : take_all(bench.status())) {
      if (s.info.valid_data) {
        ++beats;
        last = s.data;
      }
    }
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GE(beats, 3);
  EXPECT_LE(beats, 8);
  EXPECT_EQ(last.state, msg::AgentState::kIdle);
  EXPECT_DOUBLE_EQ(last.heartbeat_period, msg::kHeartbeatPeriod);
  EXPECT_NE(std::find(last.actions.begin(), last.actions.end(), "pick"), last.actions.end());
  ASSERT_EQ(bench.status().liveliness().value().alive_count, 1u);

  agent->kill(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  bool lost = false;
  while (!lost && std::chrono::steady_clock::now() - killed < 10s) {
    std::this_thread::sleep_for(20ms);
    (void)bench.status().take();
    lost = bench.status().liveliness().value().alive_count == 0;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  ASSERT_TRUE(lost);
  EXPECT_LT(seconds, msg::kAgentLease + 2.0);
  RecordProperty("liveliness_lost_after_s", std::to_string(seconds));
}

TEST(Agents, CleanShutdownCancelsTheRunningStepAndDisposesTheAgentsInstance) {
  StepBench bench(kShutdown);
  auto sim = test::start_sim(kShutdown, test::test_scenario());
  ASSERT_TRUE(sim);
  auto agent = test::start_agent(kShutdown, "r1", "base", test::test_scenario(), 4.0);
  ASSERT_TRUE(agent);
  ASSERT_TRUE(bench.wait_for_agent("r1", kBase, 20s));
  ASSERT_TRUE(bench.send(bench.command("r1", kBase, 31, "longMove", {"l1"})));
  ASSERT_FALSE(bench.results_until(31, msg::StepState::kRunning, 10s).empty());
  (void)bench.status().take();
  agent->kill(SIGINT);  // (the simulator's clean exit is tested with SIGTERM)
  const auto rs = bench.results_until_final(31, 10s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kCanceled);
  EXPECT_EQ(rs.back().reason, "agent shutting down");
  bool shutdown_seen = false, disposed = false;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (!disposed && std::chrono::steady_clock::now() < end) {
    for (auto& s : take_all(bench.status())) {
      if (s.info.valid_data && s.data.state == msg::AgentState::kShutdown) shutdown_seen = true;
      if (s.info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED && s.data.robot_id == "r1") {
        disposed = true;
      }
    }
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(shutdown_seen);
  EXPECT_TRUE(disposed) << "the AgentStatus instance was not disposed";
  EXPECT_EQ(agent->wait(10s), 0);
}
