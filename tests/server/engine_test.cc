// The execution engine's state machine, driven directly (no DDS): every request ends in exactly
// one terminal state, steps are never sent twice under new ids, sensing outcomes select
// branches, failures replan, cancel and lost agents end requests in bounded time.

#include <gtest/gtest.h>

#include <set>

#include "server/engine/engine.h"

using namespace kvp;
using namespace kvp::server;
using namespace std::chrono_literals;

namespace {

struct Recorder : Outbox {
  std::vector<msg::StepCommand> commands;
  std::vector<msg::Plan> plans;
  std::vector<msg::ExecutionStatus> statuses;
  std::vector<PlanJob> jobs;
  void send_command(const msg::StepCommand& c) override { commands.push_back(c); }
  void publish_plan(const msg::Plan& p) override { plans.push_back(p); }
  void publish_status(const msg::ExecutionStatus& s) override { statuses.push_back(s); }
  void start_planning(PlanJob job) override { jobs.push_back(std::move(job)); }
  // What world_contradiction answers, and what it was asked.
  std::optional<std::string> contradiction;
  std::vector<std::vector<std::string>> excluded;
  std::optional<std::string> world_contradiction(const msg::PlanRequest&,
                                                 const std::vector<ExecutedStep>&,
                                                 const std::vector<std::string>& exclude) override {
    excluded.push_back(exclude);
    return contradiction;
  }

  // What robot_distances answers (per robot, m), and the task names it was asked about.
  std::map<std::string, double> distances;
  std::vector<std::vector<std::string>> distance_names;
  std::map<std::string, double> robot_distances(const std::vector<std::string>&,
                                                const std::vector<std::string>& names) override {
    distance_names.push_back(names);
    return distances;
  }

  int terminal_count(const std::string& id) const {
    int n = 0;
    for (const auto& s : statuses) n += s.request_id == id && msg::is_terminal(s.state);
    return n;
  }
  msg::RequestState last_state() const { return statuses.back().state; }
};

msg::PlanRequest request(const std::string& id, bool execute,
                         std::vector<std::string> robots = {"r1"}) {
  msg::PlanRequest r;
  r.request_id = id;
  r.client_id = "c";
  r.robot_ids = std::move(robots);
  r.domain = "d";
  r.problem = "p";
  r.options.mode = execute ? msg::Mode::kPlanAndExecute : msg::Mode::kPlanOnly;
  return r;
}

msg::PlanNode action(uint32_t id, std::string name, msg::Role role,
                     std::vector<msg::PlanEdge> edges) {
  msg::PlanNode n;
  n.step_id = id;
  n.action = std::move(name);
  n.role = role;
  n.edges = std::move(edges);
  return n;
}
msg::PlanNode goal(uint32_t id) {
  msg::PlanNode n;
  n.step_id = id;
  n.kind = msg::NodeKind::kGoal;
  return n;
}
msg::PlanEdge next(uint32_t child) { return {{}, child}; }
msg::PlanEdge when(bool flag, uint32_t child) {
  return {{msg::OutcomeKind::kBool, flag, ""}, child};
}

// move -> sense -> branch on spillable (true: upright -> goal) (false: fast -> goal)
PlanJobResult branching_plan(const PlanJob& job) {
  PlanJobResult r{job.request_id, job.client_id, job.revision, {}};
  r.plan.status = msg::PlanStatus::kSolved;
  msg::PlanNode branch;
  branch.step_id = 3;
  branch.kind = msg::NodeKind::kBranch;
  branch.sensed = "spillable(c)";
  branch.edges = {when(true, 3), when(false, 4)};
  r.plan.nodes = {action(1, "move", msg::Role::kBase, {next(1)}),
                  action(2, "sense", msg::Role::kForceSensor, {next(2)}),
                  branch,
                  action(4, "upright", msg::Role::kArm, {next(5)}),
                  action(5, "fast", msg::Role::kArm, {next(6)}),
                  goal(6),
                  goal(7)};
  r.plan.nodes[1].sensed = "spillable(c)";
  return r;
}

PlanJobResult line_plan(const PlanJob& job, int steps) {
  PlanJobResult r{job.request_id, job.client_id, job.revision, {}};
  r.plan.status = msg::PlanStatus::kSolved;
  for (int i = 0; i < steps; ++i) {
    r.plan.nodes.push_back(action(100 * job.revision + i, "a" + std::to_string(i), msg::Role::kArm,
                                  {next(static_cast<uint32_t>(i + 1))}));
  }
  r.plan.nodes.push_back(goal(100 * job.revision + steps));
  return r;
}

msg::StepResult result_of(const msg::StepCommand& c, msg::StepState state, msg::Outcome o = {}) {
  msg::StepResult r;
  r.robot_id = c.robot_id;
  r.role = c.role;
  r.incarnation = c.incarnation;
  r.command_id = c.command_id;
  r.request_id = c.request_id;
  r.step_id = c.step_id;
  r.state = state;
  r.outcome = o;
  r.reason = state == msg::StepState::kFailed ? "gripper slipped" : "";
  return r;
}

struct EngineTest : ::testing::Test {
  Recorder out;
  EngineConfig config;
  std::unique_ptr<Engine> engine;
  Engine::TimePoint now = Engine::Clock::now();

  void SetUp() override {
    config.default_max_replans = 2;
    config.replan_backoff = 0;  // replanning at once, unless a test says otherwise
    engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1"});
  }
  void beat(const std::string& robot = "r1", uint64_t current = 0) {
    for (auto role : {msg::Role::kBase, msg::Role::kArm, msg::Role::kForceSensor}) {
      msg::AgentStatus s;
      s.robot_id = robot;
      s.role = role;
      s.state = current ? msg::AgentState::kBusy : msg::AgentState::kIdle;
      s.current_incarnation = current ? engine->incarnation() : 0;
      s.current_command_id = current;
      engine->on_agent_status(s, now);
    }
  }
  void advance(std::chrono::milliseconds d) {
    now += d;
    engine->on_tick(now);
  }
  // Acknowledges and completes the last command.
  void complete(msg::Outcome o = {}) {
    const auto c = out.commands.back();
    engine->on_step_result(result_of(c, msg::StepState::kAccepted), now);
    engine->on_step_result(result_of(c, msg::StepState::kSucceeded, o), now);
  }
};

}  // namespace

TEST_F(EngineTest, PlanOnlySucceedsWithThePlan) {
  engine->on_request(request("q", false), now);
  ASSERT_EQ(out.jobs.size(), 1u);
  EXPECT_EQ(out.statuses[0].state, msg::RequestState::kAccepted);
  EXPECT_EQ(out.statuses[1].state, msg::RequestState::kPlanning);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  ASSERT_EQ(out.plans.size(), 1u);
  EXPECT_EQ(out.plans[0].revision, 1u);
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
  EXPECT_TRUE(out.commands.empty());
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, UnsolvablePlanFailsWithTheReason) {
  engine->on_request(request("q", true), now);
  auto r = line_plan(out.jobs[0], 1);
  r.plan.status = msg::PlanStatus::kUnsolvable;
  r.plan.reason = "search exhausted";
  r.plan.nodes.clear();
  engine->on_plan(r, now);
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_EQ(out.statuses.back().reason, "search exhausted");
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, SensingOutcomeSelectsTheBranch) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(branching_plan(out.jobs[0]), now);
  ASSERT_EQ(out.commands.size(), 1u);
  EXPECT_EQ(out.commands[0].action, "move");
  EXPECT_EQ(out.commands[0].role, msg::Role::kBase);
  complete();
  ASSERT_EQ(out.commands.back().action, "sense");
  complete({msg::OutcomeKind::kBool, false, ""});
  ASSERT_EQ(out.commands.back().action, "fast");
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
  EXPECT_FLOAT_EQ(out.statuses.back().progress, 1.0f);
  ASSERT_EQ(out.statuses.back().branches.size(), 1u);
  EXPECT_EQ(out.statuses.back().branches[0].step_id, 3u);
  EXPECT_FALSE(out.statuses.back().branches[0].outcome.flag);
  EXPECT_EQ(out.commands.size(), 3u);
  EXPECT_EQ(out.terminal_count("q"), 1);
  // Node states: the branch not taken is skipped.
  for (const auto& n : out.statuses.back().nodes) {
    if (n.step_id == 4) {
      EXPECT_EQ(n.state, msg::NodeState::kSkipped);
    }
    if (n.step_id == 5) {
      EXPECT_EQ(n.state, msg::NodeState::kDone);
    }
  }
}

TEST_F(EngineTest, UnacknowledgedCommandIsResentWithTheSameId) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  ASSERT_EQ(out.commands.size(), 1u);
  advance(1500ms);
  beat();
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_EQ(out.commands[1].command_id, out.commands[0].command_id);
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
}

TEST_F(EngineTest, FailedStepReplansFromTheExecutedHistory) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 3), now);
  complete();
  const auto c = out.commands.back();
  engine->on_step_result(result_of(c, msg::StepState::kFailed), now);
  ASSERT_EQ(out.jobs.size(), 2u);
  EXPECT_EQ(out.jobs[1].revision, 2u);
  ASSERT_EQ(out.jobs[1].history.size(), 1u);
  EXPECT_EQ(out.jobs[1].history[0].action, "a0");
  EXPECT_NE(out.statuses.back().reason.find("gripper slipped"), std::string::npos);
  engine->on_plan(line_plan(out.jobs[1], 1), now);
  EXPECT_EQ(out.plans.back().revision, 2u);
  EXPECT_NE(out.commands.back().command_id, c.command_id);
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
  EXPECT_EQ(out.statuses.back().revision, 2u);
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, FailsWhenNoReplanningAttemptIsLeft) {
  beat();
  engine->on_request(request("q", true), now);
  for (uint32_t attempt = 0; attempt < 3; ++attempt) {
    engine->on_plan(line_plan(out.jobs.back(), 1), now);
    auto failed = result_of(out.commands.back(), msg::StepState::kFailed);
    failed.reason = "failure " + std::to_string(attempt);  // a new way each time
    engine->on_step_result(failed, now);
  }
  EXPECT_EQ(out.jobs.size(), 3u);  // the first plan and two replans
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("no replanning attempt left"), std::string::npos);
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, CancelStopsTheRunningStep) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  const auto c = out.commands.back();
  engine->on_step_result(result_of(c, msg::StepState::kRunning), now);
  msg::Cancel cancel{"q", "c", "operator", {}};
  engine->on_cancel(cancel, now);
  ASSERT_EQ(out.commands.back().kind, msg::CommandKind::kStop);
  EXPECT_EQ(out.commands.back().command_id, c.command_id);
  EXPECT_EQ(out.last_state(), msg::RequestState::kCanceling);
  engine->on_step_result(result_of(c, msg::StepState::kCanceled), now);
  EXPECT_EQ(out.last_state(), msg::RequestState::kCanceled);
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, CancelEndsInBoundedTimeWhenTheAgentNeverConfirms) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kRunning), now);
  engine->on_cancel({"q", "c", "", {}}, now);
  for (int i = 0; i < 35; ++i) {
    now += 100ms;
    beat("r1", out.commands.back().command_id);
    engine->on_tick(now);
  }
  EXPECT_EQ(out.last_state(), msg::RequestState::kCanceled);
  EXPECT_NE(out.statuses.back().reason.find("did not confirm"), std::string::npos);
}

TEST_F(EngineTest, CancelWhilePlanningEndsCanceledWhenThePlannerReturns) {
  engine->on_request(request("q", true), now);
  engine->on_cancel({"q", "c", "", {}}, now);
  EXPECT_TRUE(out.jobs[0].cancel->load());
  EXPECT_EQ(out.last_state(), msg::RequestState::kCanceling);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  EXPECT_EQ(out.last_state(), msg::RequestState::kCanceled);
  EXPECT_TRUE(out.commands.empty());
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, LostAgentFailsTheRequestOfItsRobot) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kRunning), now);
  engine->on_agent_lost("r1", msg::Role::kArm, now);
  // It may be unreachable only: the step waits for it, then the request fails.
  EXPECT_FALSE(msg::is_terminal(out.last_state()));
  advance(std::chrono::milliseconds(static_cast<int>(config.lost_agent_wait * 1000) + 50));
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("lost"), std::string::npos);
  EXPECT_EQ(out.terminal_count("q"), 1);
}

TEST_F(EngineTest, AnAgentBackAfterALossIsAskedAboutItsStepAndTheRequestGoesOn) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  const auto step = out.commands.back();
  engine->on_step_result(result_of(step, msg::StepState::kRunning), now);
  engine->on_agent_lost("r1", msg::Role::kArm, now);  // e.g. this server stalled a moment
  advance(100ms);
  beat();  // the same agent run
  ASSERT_EQ(out.commands.back().kind, msg::CommandKind::kQuery);
  EXPECT_EQ(out.commands.back().command_id, step.command_id);
  engine->on_step_result(result_of(step, msg::StepState::kSucceeded), now);
  EXPECT_EQ(out.commands.back().action, "a1");
  EXPECT_EQ(out.commands.back().robot_id, "r1");
  EXPECT_EQ(out.jobs.size(), 1u) << "no replanning";
  advance(std::chrono::milliseconds(static_cast<int>(config.lost_agent_wait * 1000) + 50));
  EXPECT_FALSE(msg::is_terminal(out.last_state()));
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
}

TEST_F(EngineTest, ARequestWhoseRobotRanStepsIsNotMovedToAnotherRobotWhenItsAgentIsLost) {
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1", "r2"});
  beat("r1");
  beat("r2");
  engine->on_request(request("q", true, {}), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  const std::string robot = out.commands.back().robot_id;
  complete();  // a0 ran on `robot` (it may have lifted something into its hand)
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kRunning), now);
  const size_t sent = out.commands.size();
  engine->on_agent_lost(robot, msg::Role::kArm, now);
  advance(std::chrono::milliseconds(static_cast<int>(config.lost_agent_wait * 1000) + 50));
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("not moved to another robot"), std::string::npos)
      << out.statuses.back().reason;
  EXPECT_EQ(out.jobs.size(), 1u);
  EXPECT_EQ(out.commands.size(), sent) << "nothing sent to the other robot";
}

TEST_F(EngineTest, AFirstStepNeverAcknowledgedMovesToAnotherRobotWhenItsAgentIsLost) {
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1", "r2"});
  beat("r1");
  beat("r2");
  engine->on_request(request("q", true, {}), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  const std::string robot = out.commands.back().robot_id;
  engine->on_agent_lost(robot, msg::Role::kArm, now);
  advance(std::chrono::milliseconds(static_cast<int>(config.lost_agent_wait * 1000) + 50));
  ASSERT_EQ(out.jobs.size(), 2u) << "replanned for another robot";
  engine->on_plan(line_plan(out.jobs[1], 1), now);
  EXPECT_NE(out.commands.back().robot_id, robot);
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
}

TEST_F(EngineTest, SilentAgentIsDetectedByMissingHeartbeats) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kRunning), now);
  // agent_stale_after, then lost_agent_wait.
  for (int i = 0; i < 40 && !msg::is_terminal(out.last_state()); ++i) advance(100ms);
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
}

TEST_F(EngineTest, DuplicateRequestIdIsNotStartedAgain) {
  engine->on_request(request("q", false), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  engine->on_request(request("q", false), now);
  EXPECT_EQ(out.jobs.size(), 1u);
  // Idempotent: the re-delivered request is answered with its outcome again, not run again.
  EXPECT_EQ(out.terminal_count("q"), 2);
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
}

TEST_F(EngineTest, UnknownRobotFailsWithTheReason) {
  engine->on_request(request("q", true, {"nobody"}), now);
  EXPECT_TRUE(out.jobs.empty());
  ASSERT_EQ(out.plans.size(), 1u);
  EXPECT_EQ(out.plans[0].status, msg::PlanStatus::kInvalid);
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("nobody"), std::string::npos);
}

TEST_F(EngineTest, DispatchWaitsForABusyRobotThenRuns) {
  beat();
  engine->on_request(request("a", true, {}), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  engine->on_request(request("b", true, {}), now);
  engine->on_plan(line_plan(out.jobs[1], 1), now);
  ASSERT_EQ(out.commands.size(), 1u);  // b waits: r1 is held by a
  EXPECT_EQ(out.commands[0].request_id, "a");
  complete();
  advance(100ms);
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_EQ(out.commands[1].request_id, "b");
  complete();
  EXPECT_EQ(out.terminal_count("a"), 1);
  EXPECT_EQ(out.terminal_count("b"), 1);
}

// Three idle robots: the nearest to the task's objects executes; a robot whose distance the
// world does not give comes after those it gives; a busy near robot loses to an idle far one.
TEST_F(EngineTest, DispatchPrefersTheNearestIdleRobot) {
  const std::vector<std::string> fleet = {"r1", "r2", "r3"};
  struct Case {
    std::map<std::string, double> distances;
    std::string expected;
  };
  const std::vector<Case> cases = {{{{"r1", 5.0}, {"r2", 0.5}, {"r3", 2.0}}, "r2"},
                                   {{{"r1", 5.0}, {"r2", 3.5}, {"r3", 0.25}}, "r3"},
                                   {{{"r3", 4.0}}, "r3"},
                                   {{}, "r1"}};  // no world: the robot id decides
  for (size_t k = 0; k < cases.size(); ++k) {
    out = Recorder{};
    engine = std::make_unique<Engine>(out, config, fleet);
    for (const auto& r : fleet) beat(r);
    out.distances = cases[k].distances;
    engine->on_request(request("d", true, {}), now);
    auto plan = line_plan(out.jobs[0], 1);
    plan.plan.nodes[0].arguments = {"c7", "table"};
    engine->on_plan(plan, now);
    ASSERT_EQ(out.commands.size(), 1u) << k;
    EXPECT_EQ(out.commands[0].robot_id, cases[k].expected) << k;
    ASSERT_FALSE(out.distance_names.empty());
    EXPECT_EQ(out.distance_names.back(), (std::vector<std::string>{"c7", "table"}));
  }
  // r2 is nearest but held by "a": "b" goes to the idle r1, far as it is.
  out = Recorder{};
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1", "r2"});
  beat("r1");
  beat("r2");
  out.distances = {{"r2", 0.1}};
  engine->on_request(request("a", true, {}), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  ASSERT_EQ(out.commands.size(), 1u);
  EXPECT_EQ(out.commands[0].robot_id, "r2");
  out.distances = {{"r1", 9.0}, {"r2", 0.1}};
  engine->on_request(request("b", true, {}), now);
  engine->on_plan(line_plan(out.jobs[1], 1), now);
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_EQ(out.commands[1].robot_id, "r1");
}

// A plan that names no robot (left to dispatch) is published again, same revision, with the
// robot that executes it on every action node; a plan naming its robots is not.
TEST_F(EngineTest, TheDispatchedRobotIsNamedInThePlan) {
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1", "r2"});
  beat("r2");
  engine->on_request(request("open", true, {}), now);
  engine->on_plan(branching_plan(out.jobs[0]), now);
  ASSERT_EQ(out.plans.size(), 2u);
  EXPECT_EQ(out.plans[0].revision, out.plans[1].revision);
  for (const auto& n : out.plans[0].nodes) EXPECT_EQ(n.robot_id, "");
  for (const auto& n : out.plans[1].nodes) {
    EXPECT_EQ(n.robot_id, n.kind == msg::NodeKind::kAction ? "r2" : "") << n.step_id;
  }
  ASSERT_FALSE(out.commands.empty());
  EXPECT_EQ(out.commands[0].robot_id, "r2");
  // Named by the planner: published once.
  engine->on_request(request("named", true, {"r2"}), now);
  auto named = line_plan(out.jobs[1], 1);
  for (auto& n : named.plan.nodes) n.robot_id = n.kind == msg::NodeKind::kAction ? "r2" : "";
  const size_t before = out.plans.size();
  engine->on_plan(named, now);
  EXPECT_EQ(out.plans.size(), before + 1);
}

TEST_F(EngineTest, AbortAllEndsEveryActiveRequest) {
  beat();
  engine->on_request(request("a", true), now);
  engine->on_request(request("b", false), now);
  engine->abort_all("shutdown", now);
  EXPECT_EQ(engine->active_requests(), 0u);
  EXPECT_EQ(out.terminal_count("a"), 1);
  EXPECT_EQ(out.terminal_count("b"), 1);
}

TEST_F(EngineTest, RunTimeArgumentsTakeTheSensedValue) {
  beat();
  engine->on_request(request("q", true), now);
  PlanJobResult r{out.jobs[0].request_id, out.jobs[0].client_id, out.jobs[0].revision, {}};
  r.plan.status = msg::PlanStatus::kSolved;
  r.plan.nodes = {action(1, "look", msg::Role::kBase, {next(1)}),
                  action(2, "pick", msg::Role::kArm, {next(2)}), goal(3)};
  r.plan.nodes[0].sensed = "where(b1)";
  r.plan.nodes[1].arguments = {"b1", "[where(b1)]"};
  engine->on_plan(r, now);
  complete({msg::OutcomeKind::kValue, false, "loc7"});
  ASSERT_EQ(out.commands.back().action, "pick");
  EXPECT_EQ(out.commands.back().arguments, (std::vector<std::string>{"b1", "loc7"}));
}

TEST_F(EngineTest, BranchOnAValueNeverSensedFailsWithTheReason) {
  beat();
  config.default_max_replans = 0;
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1"});
  beat();
  engine->on_request(request("q", true), now);
  auto r = branching_plan(out.jobs[0]);
  r.plan.nodes[1].sensed.clear();  // the sensing step does not say what it senses
  engine->on_plan(r, now);
  complete();
  complete({msg::OutcomeKind::kBool, true, ""});
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("never sensed"), std::string::npos);
}

TEST_F(EngineTest, AWorldContradictionBeforeTheNextStepReplansOnce) {
  beat();
  engine->on_request(request("w", true), now);
  engine->on_plan(line_plan(out.jobs[0], 3), now);
  ASSERT_EQ(out.commands.size(), 1u);
  EXPECT_TRUE(out.excluded.empty());  // the first step comes straight from the plan
  out.contradiction = "c2 is at target, not at source";
  complete();
  // Not dispatched: replanned from the history, the step that just ran kept.
  ASSERT_EQ(out.commands.size(), 1u);
  ASSERT_EQ(out.jobs.size(), 2u);
  ASSERT_EQ(out.jobs[1].history.size(), 1u);
  // What the step just moved is not judged on a world state that may not show it yet.
  EXPECT_EQ(out.excluded.back(), out.jobs[1].history[0].arguments);
  EXPECT_NE(out.statuses.back().reason.find("the world changed: c2 is at target"),
            std::string::npos)
      << out.statuses.back().reason;
  // The new plan was made for that world: the same contradiction does not replan again.
  engine->on_plan(line_plan(out.jobs[1], 2), now);
  ASSERT_EQ(out.commands.size(), 2u);
  complete();
  EXPECT_EQ(out.jobs.size(), 2u);
  ASSERT_EQ(out.commands.size(), 3u);
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
  EXPECT_EQ(out.terminal_count("w"), 1);
}

// --- exactly once (issue 12): identity, epochs, retrieval instead of re-execution

namespace {

msg::AgentStatus heartbeat(const Engine& e, msg::Role role, uint64_t agent_run, uint64_t current,
                           uint64_t last, msg::StepState last_state = msg::StepState::kSucceeded) {
  msg::AgentStatus s;
  s.robot_id = "r1";
  s.role = role;
  s.agent_incarnation = agent_run;
  s.state = current ? msg::AgentState::kBusy : msg::AgentState::kIdle;
  s.current_incarnation = current ? e.incarnation() : 0;
  s.current_command_id = current;
  s.last_incarnation = last ? e.incarnation() : 0;
  s.last_command_id = last;
  s.last_state = last_state;
  return s;
}

size_t executes_of_step(const Recorder& out, uint32_t step_id) {
  std::set<uint64_t> ids;
  for (const auto& c : out.commands) {
    if (c.kind == msg::CommandKind::kExecute && c.step_id == step_id) ids.insert(c.command_id);
  }
  return ids.size();
}

}  // namespace

TEST_F(EngineTest, CommandsCarryTheIncarnationAndResultsOfAnotherRunAreIgnored) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  const auto c = out.commands.back();
  EXPECT_EQ(c.incarnation, engine->incarnation());
  EXPECT_NE(c.incarnation, 0u);
  auto foreign = result_of(c, msg::StepState::kSucceeded);
  foreign.incarnation = c.incarnation + 1;  // an answer from an old entry of another server run
  engine->on_step_result(foreign, now);
  EXPECT_EQ(out.last_state(), msg::RequestState::kExecuting);
  complete();
  EXPECT_EQ(out.last_state(), msg::RequestState::kSucceeded);
  // Two engines (two server runs) never share an incarnation.
  Recorder other;
  Engine second(other, config, {"r1"});
  EXPECT_NE(second.incarnation(), engine->incarnation());
}

TEST_F(EngineTest, ALateResultIsQueriedNeverReExecuted) {
  engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 7, 0, 0), now);
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  const auto c = out.commands.back();
  EXPECT_EQ(c.agent_incarnation, 7u);
  engine->on_step_result(result_of(c, msg::StepState::kAccepted), now);
  // The agent finished (its heartbeat says so) but the result was lost: the server asks.
  for (int i = 0; i < 50; ++i) {
    now += 100ms;
    engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 7, 0, c.command_id), now);
    engine->on_tick(now);
  }
  EXPECT_EQ(out.last_state(), msg::RequestState::kExecuting);
  ASSERT_EQ(out.commands.back().kind, msg::CommandKind::kQuery);
  EXPECT_EQ(out.commands.back().command_id, c.command_id);
  EXPECT_EQ(executes_of_step(out, c.step_id), 1u);
  engine->on_step_result(result_of(c, msg::StepState::kSucceeded), now);
  EXPECT_EQ(out.commands.back().kind, msg::CommandKind::kExecute);
  EXPECT_NE(out.commands.back().step_id, c.step_id);  // the next step
}

TEST_F(EngineTest, AnIdleHeartbeatDoesNotFailARunningStepItAsksForTheResult) {
  engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 7, 0, 0), now);
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  const auto c = out.commands.back();
  engine->on_step_result(result_of(c, msg::StepState::kRunning), now);
  // Heartbeats that overtook the command (idle, never saw it) for 5 s: no failure, no new id.
  for (int i = 0; i < 50; ++i) {
    now += 100ms;
    engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 7, 0, 0), now);
    engine->on_tick(now);
  }
  EXPECT_EQ(out.last_state(), msg::RequestState::kExecuting);
  EXPECT_EQ(executes_of_step(out, c.step_id), 1u);
  EXPECT_EQ(out.commands.back().kind, msg::CommandKind::kQuery);
  // The agent answers the query: it never received the command; only then is it replanned.
  auto never = result_of(c, msg::StepState::kRejected);
  never.reason = "never received by this agent run";
  engine->on_step_result(never, now);
  ASSERT_EQ(out.jobs.size(), 2u);
}

TEST_F(EngineTest, AnAgentThatRestartedMidStepFailsTheStepWithoutResendingIt) {
  engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 7, 0, 0), now);
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  const auto c = out.commands.back();
  engine->on_step_result(result_of(c, msg::StepState::kRunning), now);
  engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 8, 0, 0), now);  // a new run
  ASSERT_EQ(out.jobs.size(), 2u);  // replanning, from the history without the step
  EXPECT_TRUE(out.jobs[1].history.empty());
  EXPECT_NE(out.statuses.back().reason.find("restarted"), std::string::npos);
  EXPECT_EQ(executes_of_step(out, c.step_id), 1u);
}

TEST_F(EngineTest, TheSameStepFailingTheSameWayTwiceEndsTheRequest) {
  beat();
  config.default_max_replans = 5;
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1"});
  beat();
  engine->on_request(request("q", true), now);
  for (int attempt = 0; attempt < 2; ++attempt) {
    engine->on_plan(line_plan(out.jobs.back(), 1), now);
    engine->on_step_result(result_of(out.commands.back(), msg::StepState::kFailed), now);
  }
  EXPECT_EQ(out.jobs.size(), 2u);
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("same way twice"), std::string::npos);
}

TEST_F(EngineTest, ReplanningBacksOff) {
  config.replan_backoff = 0.5;
  engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1"});
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kFailed), now);
  EXPECT_EQ(out.jobs.size(), 1u);  // not yet
  advance(300ms);
  EXPECT_EQ(out.jobs.size(), 1u);
  advance(300ms);
  ASSERT_EQ(out.jobs.size(), 2u);
  engine->on_plan(line_plan(out.jobs[1], 1), now);
  auto second = result_of(out.commands.back(), msg::StepState::kFailed);
  second.reason = "another reason";
  engine->on_step_result(second, now);
  advance(600ms);
  EXPECT_EQ(out.jobs.size(), 2u);  // the second waits twice as long
  advance(500ms);
  EXPECT_EQ(out.jobs.size(), 3u);
}

TEST_F(EngineTest, ARequestIsNamedByClientAndIdAndAReusedIdIsRefused) {
  engine->on_request(request("q", false), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  auto other_client = request("q", false);
  other_client.client_id = "d";
  engine->on_request(other_client, now);
  EXPECT_EQ(out.jobs.size(), 2u);  // the same id from another client is another request
  engine->on_plan(line_plan(out.jobs[1], 1), now);
  const size_t plans = out.plans.size();
  engine->on_request(request("q", false), now);  // re-delivered, same content: nothing new
  EXPECT_EQ(out.plans.size(), plans);
  auto changed = request("q", false);
  changed.problem = "another problem";
  engine->on_request(changed, now);
  EXPECT_EQ(out.jobs.size(), 2u);
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_EQ(out.statuses.back().client_id, "c");
  EXPECT_NE(out.statuses.back().reason.find("already used"), std::string::npos);
  EXPECT_EQ(out.plans.back().status, msg::PlanStatus::kInvalid);
}

TEST_F(EngineTest, ACommandDependsOnTheEffectsOfTheStepsBeforeIt) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  EXPECT_TRUE(out.commands.back().depends_on.empty());
  const auto c = out.commands.back();
  engine->on_step_result(result_of(c, msg::StepState::kAccepted), now);
  auto done = result_of(c, msg::StepState::kSucceeded);
  done.effect = {"agent/r1/arm", 41};
  engine->on_step_result(done, now);
  ASSERT_EQ(out.commands.back().depends_on.size(), 1u);
  EXPECT_EQ(out.commands.back().depends_on[0].source_id, "agent/r1/arm");
  EXPECT_EQ(out.commands.back().depends_on[0].sequence_number, 41u);
}

TEST_F(EngineTest, ACancelsReasonIsKeptInTheFinalStatus) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  const auto c = out.commands.back();
  engine->on_step_result(result_of(c, msg::StepState::kRunning), now);
  engine->on_cancel({"q", "c", "operator pressed stop", {}}, now);
  engine->on_step_result(result_of(c, msg::StepState::kCanceled), now);
  EXPECT_EQ(out.last_state(), msg::RequestState::kCanceled);
  EXPECT_NE(out.statuses.back().reason.find("operator pressed stop"), std::string::npos);
}

TEST_F(EngineTest, ACancelFromAnotherClientIsNotHonoured) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  engine->on_cancel({"q", "intruder", "", {}}, now);
  EXPECT_EQ(out.last_state(), msg::RequestState::kExecuting);
}

// Step ids are per revision: after a replanning the status names every branch taken and every
// step executed with the revision it belongs to, and each executed step carries its robot, role,
// start and end and outcome (issue 17).
TEST_F(EngineTest, TheStatusNamesEachExecutedStepAndBranchWithItsRevision) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(branching_plan(out.jobs[0]), now);
  complete();                                      // r1:1 move
  complete({msg::OutcomeKind::kBool, false, ""});  // r1:2 sense -> false, r1:3 branch
  ASSERT_EQ(out.commands.back().action, "fast");   // r1:5
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kAccepted), now);
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kFailed), now);
  ASSERT_EQ(out.jobs.size(), 2u);
  engine->on_plan(branching_plan(out.jobs[1]), now);  // revision 2: the same step ids again
  complete();                                         // r2:1 move
  complete({msg::OutcomeKind::kBool, true, ""});      // r2:2 sense -> true, r2:3 branch
  ASSERT_EQ(out.commands.back().action, "upright");   // r2:4
  complete();
  ASSERT_EQ(out.last_state(), msg::RequestState::kSucceeded);
  const auto& s = out.statuses.back();
  EXPECT_EQ(s.revision, 2u);
  ASSERT_EQ(s.branches.size(), 2u);
  EXPECT_EQ(s.branches[0].step_id, 3u);
  EXPECT_EQ(s.branches[0].revision, 1u);
  EXPECT_FALSE(s.branches[0].outcome.flag);
  EXPECT_EQ(s.branches[1].step_id, 3u);
  EXPECT_EQ(s.branches[1].revision, 2u);
  EXPECT_TRUE(s.branches[1].outcome.flag);

  struct Want {
    uint32_t revision, step;
    const char* action;
    msg::Role role;
    msg::NodeState state;
  };
  const std::vector<Want> want = {
      {1, 1, "move", msg::Role::kBase, msg::NodeState::kDone},
      {1, 2, "sense", msg::Role::kForceSensor, msg::NodeState::kDone},
      {1, 5, "fast", msg::Role::kArm, msg::NodeState::kFailed},
      {2, 1, "move", msg::Role::kBase, msg::NodeState::kDone},
      {2, 2, "sense", msg::Role::kForceSensor, msg::NodeState::kDone},
      {2, 4, "upright", msg::Role::kArm, msg::NodeState::kDone},
  };
  ASSERT_EQ(s.executed.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    const auto& e = s.executed[i];
    EXPECT_EQ(e.revision, want[i].revision) << i;
    EXPECT_EQ(e.step_id, want[i].step) << i;
    EXPECT_EQ(e.action, want[i].action) << i;
    EXPECT_EQ(e.role, want[i].role) << i;
    EXPECT_EQ(e.state, want[i].state) << i;
    EXPECT_EQ(e.robot_id, "r1") << i;
    EXPECT_NE(e.start, msg::Time{}) << i;
    EXPECT_NE(e.end, msg::Time{}) << i;
    const auto ns = [](const msg::Time& t) { return int64_t(t.sec) * 1000000000 + t.nanosec; };
    EXPECT_LE(ns(e.start), ns(e.end)) << i;
  }
  EXPECT_EQ(s.executed[1].outcome.kind, msg::OutcomeKind::kBool);
  EXPECT_FALSE(s.executed[1].outcome.flag);
  EXPECT_TRUE(s.executed[4].outcome.flag);
  EXPECT_EQ(s.executed[0].outcome.kind, msg::OutcomeKind::kNone);
}

// Issue 17, item 4: a robot without a live agent for a role the plan needs is refused naming
// that role, not "some role".
TEST_F(EngineTest, NoAliveAgentNamesTheMissingRole) {
  auto beat_base_and_arm = [&] {
    for (auto role : {msg::Role::kBase, msg::Role::kArm}) {
      msg::AgentStatus s;
      s.robot_id = "r1";
      s.role = role;
      s.state = msg::AgentState::kIdle;
      engine->on_agent_status(s, now);
    }
  };
  beat_base_and_arm();
  engine->on_request(request("q", true), now);
  engine->on_plan(branching_plan(out.jobs[0]), now);  // base, force sensor and arm steps
  for (int i = 0; i < 60 && !msg::is_terminal(out.last_state()); ++i) {
    advance(200ms);
    beat_base_and_arm();
  }
  ASSERT_EQ(out.last_state(), msg::RequestState::kFailed);
  const auto& reason = out.statuses.back().reason;
  EXPECT_NE(reason.find("robot 'r1' has no alive agent for the role(s) the plan needs: "
                        "force_sensor"),
            std::string::npos)
      << reason;
  EXPECT_TRUE(out.commands.empty());
}

// Standby takeover (issue 14): a second engine (another server run) resumes what the first was
// executing, from the first's last status and plan, as a standby does.
namespace {

struct Takeover : EngineTest {
  Recorder out_b;
  std::unique_ptr<Engine> b;  // the server run that takes over
  msg::Plan plan_a;

  // Runs request "q" (a 3-step line plan) on engine A until its second step was sent.
  msg::ExecutionStatus run_a_to_second_step() {
    engine->on_agent_status(heartbeat(*engine, msg::Role::kArm, 7, 0, 0), now);
    engine->on_request(request("q", true), now);
    engine->on_plan(line_plan(out.jobs[0], 3), now);
    plan_a = out.plans.back();
    complete();  // step 1 done, step 2 sent
    b = std::make_unique<Engine>(out_b, config, std::vector<std::string>{"r1"});
    return out.statuses.back();
  }
  // The same, but the status naming the second step's command was lost: the last one shows
  // step 1 done and nothing in flight (only the agent knows of step 2's command).
  msg::ExecutionStatus run_a_with_second_step_unknown() {
    auto st = run_a_to_second_step();
    const auto c2 = out.commands.back();
    st.in_flight = {};
    for (auto& n : st.nodes) {
      if (n.step_id == c2.step_id) n.state = msg::NodeState::kPending;
    }
    st.executed.pop_back();
    return st;
  }
  // A heartbeat of the arm agent naming commands of engine A.
  msg::AgentStatus beat_of_a(uint64_t current, uint64_t last) const {
    auto s = heartbeat(*engine, msg::Role::kArm, 7, current, last);
    return s;
  }
  size_t b_executes(uint32_t step_id) const { return executes_of_step(out_b, step_id); }
};

}  // namespace

TEST_F(Takeover, TheStepInFlightIsAskedAboutUnderTheDeadRunsIdAndNeverSentAgain) {
  const auto st = run_a_to_second_step();
  const auto c2 = out.commands.back();
  ASSERT_EQ(st.in_flight.command_id, c2.command_id);  // the status named it before it was sent
  EXPECT_EQ(st.in_flight.incarnation, engine->incarnation());
  b->on_agent_status(beat_of_a(c2.command_id, 0), now);
  b->adopt(request("q", true), st, plan_a, now);
  ASSERT_FALSE(out_b.commands.empty());
  EXPECT_EQ(out_b.commands.back().kind, msg::CommandKind::kQuery);
  EXPECT_EQ(out_b.commands.back().incarnation, engine->incarnation());
  EXPECT_EQ(out_b.commands.back().command_id, c2.command_id);
  EXPECT_EQ(b_executes(c2.step_id), 0u);
  b->on_step_result(result_of(c2, msg::StepState::kSucceeded), now);  // the agent's answer
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kExecute);
  EXPECT_EQ(out_b.commands.back().incarnation, b->incarnation());
  EXPECT_EQ(out_b.commands.back().revision, 1u);  // the same plan, followed on
  EXPECT_NE(out_b.commands.back().step_id, c2.step_id);
  EXPECT_EQ(b_executes(c2.step_id), 0u);
  b->on_step_result(result_of(out_b.commands.back(), msg::StepState::kSucceeded), now);
  EXPECT_EQ(out_b.last_state(), msg::RequestState::kSucceeded);
  // The executed steps, across both runs: three, each once, all done.
  const auto& executed = out_b.statuses.back().executed;
  ASSERT_EQ(executed.size(), 3u);
  for (const auto& e : executed) EXPECT_EQ(e.state, msg::NodeState::kDone) << e.action;
  EXPECT_EQ(out_b.statuses.back().slot, 0u);
}

TEST_F(Takeover, AStepTheAgentNeverReceivedIsSentAgainUnderTheNewRunsId) {
  const auto st = run_a_to_second_step();
  const auto c2 = out.commands.back();
  b->on_agent_status(beat_of_a(0, out.commands.front().command_id), now);
  b->adopt(request("q", true), st, plan_a, now);
  auto never = result_of(c2, msg::StepState::kRejected);
  never.reason = "was never received by this agent run";
  b->on_step_result(never, now);
  // Before sending it: the agent's last command (step 1's, of the dead run) is asked about.
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kQuery);
  EXPECT_EQ(out_b.commands.back().command_id, out.commands.front().command_id);
  b->on_step_result(result_of(out.commands.front(), msg::StepState::kSucceeded), now);
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kExecute);
  EXPECT_EQ(out_b.commands.back().step_id, c2.step_id);
  EXPECT_EQ(out_b.commands.back().incarnation, b->incarnation());
  EXPECT_EQ(b_executes(c2.step_id), 1u);
}

TEST_F(Takeover, ACommandOnlyTheAgentKnowsIsAskedAboutBeforeTheStepIsSent) {
  // The dead run's status naming step 2's command was lost: the standby's last status shows
  // step 1 done and nothing in flight, but the agent's heartbeat names step 2's command.
  const auto st = run_a_with_second_step_unknown();
  const auto c2 = out.commands.back();
  b->on_agent_status(beat_of_a(c2.command_id, 0), now);
  b->adopt(request("q", true), st, plan_a, now);
  ASSERT_FALSE(out_b.commands.empty());
  EXPECT_EQ(out_b.commands.back().kind, msg::CommandKind::kQuery);
  EXPECT_EQ(out_b.commands.back().command_id, c2.command_id);
  EXPECT_EQ(b_executes(c2.step_id), 0u) << "step 2 sent while the agent may be running it";
  b->on_step_result(result_of(c2, msg::StepState::kRunning), now);
  b->on_step_result(result_of(c2, msg::StepState::kSucceeded), now);
  EXPECT_EQ(b_executes(c2.step_id), 0u) << "step 2 ran already: never sent again";
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kExecute);
  EXPECT_NE(out_b.commands.back().step_id, c2.step_id);
}

// While the standby asks the agent about a command of the dead run, nothing tells it whose
// command that is: it may be another request's. The request's status names it in flight (and
// opens its entry) only once the answer says it is this step's; a server taking over in
// between asks the agent itself. A status naming another request's command made two requests
// wait on one answer (issue 14's takeover stall).
TEST_F(Takeover, AProbedCommandIsNamedInTheStatusOnlyOnceTheAnswerSaysItIsThisStep) {
  const auto st = run_a_with_second_step_unknown();
  const auto c2 = out.commands.back();
  b->on_agent_status(beat_of_a(c2.command_id, 0), now);
  b->adopt(request("q", true), st, plan_a, now);
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kQuery);
  ASSERT_FALSE(out_b.statuses.empty());
  for (const auto& s : out_b.statuses) {
    EXPECT_NE(s.in_flight.command_id, c2.command_id) << "named before the agent's answer";
    EXPECT_FALSE(has_step_in_flight(s));
  }
  const size_t before = out_b.statuses.size();
  b->on_step_result(result_of(c2, msg::StepState::kRunning), now);
  ASSERT_GT(out_b.statuses.size(), before) << "the answer is not published";
  const auto& confirmed = out_b.statuses.back();
  EXPECT_EQ(confirmed.in_flight.command_id, c2.command_id);
  EXPECT_EQ(confirmed.in_flight.incarnation, engine->incarnation());
  EXPECT_TRUE(has_step_in_flight(confirmed));
  b->on_step_result(result_of(c2, msg::StepState::kSucceeded), now);
  EXPECT_EQ(b_executes(c2.step_id), 0u);
  const auto& executed = out_b.statuses.back().executed;
  EXPECT_EQ(std::count_if(executed.begin(), executed.end(),
                          [&](const msg::ExecutedStep& e) { return e.step_id == c2.step_id; }),
            1);
}

TEST_F(Takeover, ALastCommandOfAnotherStepDoesNotHoldTheNextStep) {
  const auto st = run_a_with_second_step_unknown();
  const auto c1 = out.commands.front();
  const auto c2 = out.commands.back();
  b->on_agent_status(beat_of_a(0, c1.command_id), now);  // it last ran step 1
  b->adopt(request("q", true), st, plan_a, now);
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kQuery);
  EXPECT_EQ(out_b.commands.back().command_id, c1.command_id);
  b->on_step_result(result_of(c1, msg::StepState::kSucceeded), now);
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kExecute);
  EXPECT_EQ(out_b.commands.back().step_id, c2.step_id);
  EXPECT_EQ(b_executes(c2.step_id), 1u);
}

// A resumed request whose status names another request's command (and no step of its own in
// flight) neither waits for that command's answer nor takes the robot: the request that runs
// the command settles it, and the other then runs all its own steps. Adopted in the shell's
// order: statuses with a step in flight first.
TEST_F(Takeover, AStatusNamingAnotherRequestsCommandHoldsNeitherTheCommandNorTheRobot) {
  const auto st = run_a_to_second_step();
  const auto c2 = out.commands.back();
  ASSERT_TRUE(has_step_in_flight(st));
  auto phantom = st;
  phantom.request_id = "p";
  phantom.slot = 1;
  phantom.executed.clear();
  ASSERT_FALSE(has_step_in_flight(phantom));
  auto plan_p = plan_a;
  plan_p.request_id = "p";
  b->on_agent_status(beat_of_a(c2.command_id, 0), now);
  b->adopt(request("q", true), st, plan_a, now);
  b->adopt(request("p", true), phantom, plan_p, now);
  // Only q asks about the command; p waits for the robot.
  size_t queries = 0;
  for (const auto& c : out_b.commands) queries += c.kind == msg::CommandKind::kQuery;
  EXPECT_EQ(queries, 1u);
  EXPECT_EQ(out_b.commands.back().request_id, "q");
  b->on_step_result(result_of(c2, msg::StepState::kSucceeded), now);
  ASSERT_EQ(out_b.commands.back().request_id, "q");  // q's third step
  b->on_agent_status(beat_of_a(0, 0), now);
  b->on_step_result(result_of(out_b.commands.back(), msg::StepState::kSucceeded), now);
  EXPECT_EQ(out_b.terminal_count("q"), 1);
  // p runs its three steps under the new run's ids (the agent's last command was q's).
  for (int i = 0; i < 10 && out_b.terminal_count("p") == 0; ++i) {
    now += 100ms;
    b->on_tick(now);
    const auto& c = out_b.commands.back();
    if (c.request_id != "p") continue;
    if (c.kind == msg::CommandKind::kQuery) {
      b->on_step_result(result_of(c, msg::StepState::kSucceeded), now);
      continue;
    }
    b->on_step_result(result_of(c, msg::StepState::kAccepted), now);
    b->on_step_result(result_of(c, msg::StepState::kSucceeded), now);
  }
  EXPECT_EQ(out_b.terminal_count("p"), 1);
  EXPECT_EQ(out_b.statuses.back().request_id, "p");
  EXPECT_EQ(out_b.last_state(), msg::RequestState::kSucceeded);
  size_t p_steps = 0;
  for (const auto& c : out_b.commands) {
    p_steps += c.request_id == "p" && c.kind == msg::CommandKind::kExecute;
  }
  EXPECT_EQ(p_steps, 3u);
}

// A server restarted from its journal resumes without the plan: the step in flight is settled
// with its agent, then the rest is replanned, and that revision's step ids start at 1 again,
// as the core numbers them. The other agent's heartbeat still names its last command of the
// dead run, step 2 of revision 1, done and in the history. It is not asked about: no command
// of an earlier run is a step of a plan this run made, and its answer (request q, step 2)
// would have passed for revision 2's step 2, which then never ran.
TEST_F(Takeover, AReplannedStepIsNotSettledByAnEarlierRevisionsCommandOfTheSameStepId) {
  const auto numbered_plan = [](const PlanJob& job,
                                std::vector<std::pair<std::string, msg::Role>> steps) {
    PlanJobResult r{job.request_id, job.client_id, job.revision, {}};
    r.plan.status = msg::PlanStatus::kSolved;
    for (uint32_t i = 0; i < steps.size(); ++i) {
      r.plan.nodes.push_back(action(i + 1, steps[i].first, steps[i].second, {next(i + 1)}));
    }
    r.plan.nodes.push_back(goal(static_cast<uint32_t>(steps.size()) + 1));
    return r;
  };
  const auto arm = msg::Role::kArm, force = msg::Role::kForceSensor;
  engine->on_agent_status(heartbeat(*engine, arm, 7, 0, 0), now);
  engine->on_agent_status(heartbeat(*engine, force, 8, 0, 0), now);
  engine->on_request(request("q", true), now);
  engine->on_plan(numbered_plan(out.jobs[0], {{"grasp", arm}, {"sense", force}, {"lift", arm}}),
                  now);
  complete();  // grasp
  const auto sense = out.commands.back();
  ASSERT_EQ(sense.action, "sense");
  complete({msg::OutcomeKind::kBool, true, ""});
  const auto lift = out.commands.back();
  ASSERT_EQ(lift.action, "lift");
  const auto st = out.statuses.back();  // lift in flight: what the journal holds
  ASSERT_TRUE(has_step_in_flight(st));

  b = std::make_unique<Engine>(out_b, config, std::vector<std::string>{"r1"});
  b->on_agent_status(heartbeat(*engine, arm, 7, lift.command_id, 0), now);
  b->on_agent_status(heartbeat(*engine, force, 8, 0, sense.command_id), now);
  b->adopt(request("q", true), st, std::nullopt, now);  // the journal holds no plan
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kQuery);
  b->on_step_result(result_of(lift, msg::StepState::kSucceeded), now);
  ASSERT_EQ(out_b.jobs.size(), 1u);
  ASSERT_EQ(out_b.jobs[0].revision, 2u);
  b->on_plan(numbered_plan(out_b.jobs[0], {{"place", arm}, {"weigh", force}}), now);
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kExecute);
  ASSERT_EQ(out_b.commands.back().action, "place");
  b->on_step_result(result_of(out_b.commands.back(), msg::StepState::kAccepted), now);
  b->on_step_result(result_of(out_b.commands.back(), msg::StepState::kSucceeded), now);
  // weigh (revision 2, step 2) is sent, not settled by sense's answer (revision 1, step 2).
  ASSERT_EQ(out_b.commands.back().kind, msg::CommandKind::kExecute)
      << "asked about command " << out_b.commands.back().command_id << " instead";
  EXPECT_EQ(out_b.commands.back().action, "weigh");
  EXPECT_EQ(out_b.commands.back().incarnation, b->incarnation());
  b->on_step_result(result_of(out_b.commands.back(), msg::StepState::kAccepted), now);
  b->on_step_result(result_of(out_b.commands.back(), msg::StepState::kSucceeded,
                              {msg::OutcomeKind::kBool, false, ""}),
                    now);
  EXPECT_EQ(out_b.last_state(), msg::RequestState::kSucceeded);
  std::vector<std::string> done;
  for (const auto& e : out_b.statuses.back().executed) {
    if (e.state == msg::NodeState::kDone) done.push_back(e.action);
  }
  EXPECT_EQ(done, (std::vector<std::string>{"grasp", "sense", "lift", "place", "weigh"}));
}
