// The execution engine's state machine, driven directly (no DDS): every request ends in exactly
// one terminal state, steps are never sent twice under new ids, sensing outcomes select
// branches, failures replan, cancel and lost agents end requests in bounded time.

#include <gtest/gtest.h>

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
  PlanJobResult r{job.request_id, job.revision, {}};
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
  PlanJobResult r{job.request_id, job.revision, {}};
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
    engine = std::make_unique<Engine>(out, config, std::vector<std::string>{"r1"});
  }
  void beat(const std::string& robot = "r1", uint64_t current = 0) {
    for (auto role : {msg::Role::kBase, msg::Role::kArm, msg::Role::kForceSensor}) {
      msg::AgentStatus s;
      s.robot_id = robot;
      s.role = role;
      s.state = current ? msg::AgentState::kBusy : msg::AgentState::kIdle;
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
    engine->on_step_result(result_of(out.commands.back(), msg::StepState::kFailed), now);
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
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
  EXPECT_NE(out.statuses.back().reason.find("lost"), std::string::npos);
}

TEST_F(EngineTest, SilentAgentIsDetectedByMissingHeartbeats) {
  beat();
  engine->on_request(request("q", true), now);
  engine->on_plan(line_plan(out.jobs[0], 2), now);
  engine->on_step_result(result_of(out.commands.back(), msg::StepState::kRunning), now);
  for (int i = 0; i < 25 && !msg::is_terminal(out.last_state()); ++i) advance(100ms);
  EXPECT_EQ(out.last_state(), msg::RequestState::kFailed);
}

TEST_F(EngineTest, DuplicateRequestIdIsNotStartedAgain) {
  engine->on_request(request("q", false), now);
  engine->on_plan(line_plan(out.jobs[0], 1), now);
  engine->on_request(request("q", false), now);
  EXPECT_EQ(out.jobs.size(), 1u);
  EXPECT_EQ(out.terminal_count("q"), 1);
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
  PlanJobResult r{out.jobs[0].request_id, out.jobs[0].revision, {}};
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
