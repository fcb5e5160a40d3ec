#pragma once
// One non-trivial sample of every topic type, shared by the test and its peer process so each
// side knows what the other must have sent.

#include <string>

#include "idl/msg/types.h"

namespace kvp::test {

inline msg::Motion sample_motion() {
  msg::Motion m;
  m.joints.joint_names = {"j1", "j2"};
  m.joints.points = {{0.0, {0.1, 0.2}, {0.0, 0.0}}, {0.5, {0.3, -0.4}, {0.1, 0.2}}};
  m.base = {{0.0, {1.0, 2.0, 0.5}}, {1.5, {1.5, 2.5, -0.5}}};
  return m;
}

inline msg::WorldState sample_world(const std::string& key) {
  msg::WorldState w;
  w.source_id = key;
  w.sequence_number = 42;
  w.stamp = {1700000000, 5};
  w.objects = {{"block1",
                "block",
                {{1, 2, 3}, {0, 0, 0.7071067811865476, 0.7071067811865476}},
                "box 0.05 0.05 0.05",
                {{"color", "red"}}}};
  w.robots = {{"robotino1", {0.5, -0.5, 1.57}, {"j1", "j2"}, {0.1, 0.2}}};
  w.locations = {{"table", {{2, 0, 0.7}, {0, 0, 0, 1}}}};
  w.includes = {{"agent/robotino1/arm", 41}};
  return w;
}

// The instance key of a sample request's plan and status: distinct request ids get distinct
// slots, as the server's slot ring gives them.
inline uint32_t sample_slot(const std::string& request_id) {
  return static_cast<uint32_t>(std::hash<std::string>{}(request_id) % 1000003);
}

inline msg::PlanRequest sample_request(const std::string& key) {
  msg::PlanRequest r;
  r.request_id = key;
  r.client_id = "client-a";
  r.slot = sample_slot(key);
  r.robot_ids = {"robotino1"};
  r.domain = "mobile_manipulation";
  r.problem = "problem p\n  goal: K(inHand(block1))\n";
  r.options = {2.5, msg::Mode::kPlanAndExecute, 3};
  r.stamp = {1, 2};
  return r;
}

inline msg::Plan sample_plan(const std::string& key, uint32_t revision = 1) {
  msg::Plan p;
  p.slot = sample_slot(key);
  p.request_id = key;
  p.client_id = "client-a";
  p.revision = revision;
  p.status = msg::PlanStatus::kSolved;
  p.planning_time = 0.012;
  // senseWeight -> branch on isSpillable(cup1) -> transferUpright | transferFast -> goal
  msg::PlanNode sense{1,
                      msg::NodeKind::kAction,
                      "senseWeight",
                      {"cup1"},
                      "arm1",
                      msg::Role::kForceSensor,
                      {},
                      {{{}, 1}}};
  sense.sensed = "isSpillable(cup1)";
  msg::PlanNode branch{2, msg::NodeKind::kBranch, "", {}, "", msg::Role::kNone, {}, {}};
  branch.edges = {{{msg::OutcomeKind::kBool, true, ""}, 2},
                  {{msg::OutcomeKind::kBool, false, ""}, 3}};
  branch.sensed = "isSpillable(cup1)";
  msg::PlanNode upright{3,      msg::NodeKind::kAction, "transferUpright", {"cup1", "t2"},
                        "arm1", msg::Role::kArm,        sample_motion(),   {{{}, 4}}};
  msg::PlanNode fast{4,      msg::NodeKind::kAction, "transferFast",  {"cup1", "t2"},
                     "arm1", msg::Role::kArm,        sample_motion(), {{{}, 5}}};
  msg::PlanNode goal1{5, msg::NodeKind::kGoal, "", {}, "", msg::Role::kNone, {}, {}};
  msg::PlanNode goal2{6, msg::NodeKind::kGoal, "", {}, "", msg::Role::kNone, {}, {}};
  p.nodes = {sense, branch, upright, fast, goal1, goal2};
  p.stamp = {3, 4};
  return p;
}

inline msg::StepCommand sample_command(const std::string& robot) {
  msg::StepCommand c;
  c.robot_id = robot;
  c.role = msg::Role::kArm;
  c.incarnation = 0x1234567890abcdefull;
  c.command_id = 77;
  c.agent_incarnation = 0xfedcba0987654321ull;
  c.kind = msg::CommandKind::kExecute;
  c.request_id = "req-1";
  c.revision = 2;
  c.step_id = 9;
  c.action = "pickUp";
  c.arguments = {"block1", "loc2"};
  c.motion = sample_motion();
  c.depends_on = {{"agent/robotino1/arm", 42}};
  c.stamp = {5, 6};
  return c;
}

inline msg::StepResult sample_result(const std::string& robot) {
  msg::StepResult r;
  r.robot_id = robot;
  r.role = msg::Role::kForceSensor;
  r.incarnation = 0x1234567890abcdefull;
  r.command_id = 77;
  r.agent_incarnation = 3;
  r.request_id = "req-1";
  r.step_id = 9;
  r.state = msg::StepState::kSucceeded;
  r.progress = 1.0f;
  r.outcome = {msg::OutcomeKind::kValue, false, "heavy"};
  r.effect = {"agent/robotino1/force_sensor", 43};
  r.stamp = {7, 8};
  return r;
}

inline msg::ExecutionStatus sample_status(const std::string& key) {
  return {sample_slot(key),
          key,
          "client-a",
          2,
          msg::RequestState::kExecuting,
          "replanned: step 3 failed",
          {9},
          {{1, msg::NodeState::kDone}, {9, msg::NodeState::kActive}},
          {{1, {msg::OutcomeKind::kBool, true, ""}}},
          0.5f,
          {9, 10}};
}

inline msg::AgentStatus sample_agent(const std::string& robot) {
  msg::AgentStatus a;
  a.robot_id = robot;
  a.role = msg::Role::kBase;
  a.state = msg::AgentState::kBusy;
  a.agent_incarnation = 5;
  a.current_incarnation = 6;
  a.current_command_id = 77;
  a.last_incarnation = 6;
  a.last_command_id = 76;
  a.last_state = msg::StepState::kSucceeded;
  a.progress = 0.25f;
  a.actions = {"moveCloseTo"};
  a.heartbeat_period = 0.2;
  a.stamp = {11, 12};
  return a;
}

inline msg::Cancel sample_cancel(const std::string& key) {
  return {key, "client-a", "operator pressed stop", {13, 14}};
}

}  // namespace kvp::test
