#pragma once
// Plans built by hand for the unit tests of the renderings.

#include "idl/msg/types.h"

namespace kvp::client::test {

inline msg::PlanNode action(uint32_t step, std::string name, std::vector<std::string> args,
                            std::vector<msg::PlanEdge> edges, msg::Role role = msg::Role::kArm) {
  msg::PlanNode n;
  n.step_id = step;
  n.action = std::move(name);
  n.arguments = std::move(args);
  n.robot_id = "robot1";
  n.role = role;
  n.edges = std::move(edges);
  return n;
}

inline msg::PlanNode goal(uint32_t step) {
  msg::PlanNode n;
  n.step_id = step;
  n.kind = msg::NodeKind::kGoal;
  return n;
}

inline msg::Outcome flag(bool f) { return {msg::OutcomeKind::kBool, f, ""}; }
inline msg::Outcome value(std::string v) { return {msg::OutcomeKind::kValue, false, std::move(v)}; }

inline msg::PlanNode branch(uint32_t step, std::string sensed, std::vector<msg::PlanEdge> edges) {
  msg::PlanNode n;
  n.step_id = step;
  n.kind = msg::NodeKind::kBranch;
  n.sensed = std::move(sensed);
  n.edges = std::move(edges);
  return n;
}

/// 0 move -> 1 sense-spillable -> 2 branch spillable(cup1) {true: 3 pick -> 4 goal;
/// false: 5 sense-color -> 6 branch color(cup1) {red: 7 goal; blue: 8 goal}}
inline msg::Plan branching_plan() {
  msg::Plan p;
  p.request_id = "r1";
  p.revision = 2;
  p.status = msg::PlanStatus::kSolved;
  p.planning_time = 0.25;
  p.stamp = {12, 34};
  p.nodes.push_back(action(10, "move", {"robot1", "hall", "kitchen"}, {{{}, 1}}, msg::Role::kBase));
  p.nodes[0].motion.base = {{0.0, {0, 0, 0}}, {2.5, {1.0, 2.0, 0.25}}};
  p.nodes.push_back(action(11, "sense-spillable", {"cup1"}, {{{}, 2}}, msg::Role::kForceSensor));
  p.nodes[1].sensed = "spillable(cup1)";
  p.nodes.push_back(branch(12, "spillable(cup1)", {{flag(true), 3}, {flag(false), 5}}));
  p.nodes.push_back(action(13, "pick", {"cup1"}, {{{}, 4}}));
  p.nodes[3].motion.joints.joint_names = {"j1", "j2"};
  p.nodes[3].motion.joints.points = {{0.0, {0.0, 0.1}, {}}, {1.0, {0.5, 0.6}, {0.1, 0.2}}};
  p.nodes.push_back(goal(14));
  p.nodes.push_back(action(15, "sense-color", {"cup1"}, {{{}, 6}}));
  p.nodes[5].sensed = "color(cup1)";
  p.nodes.push_back(branch(16, "color(cup1)", {{value("red"), 7}, {value("blue"), 8}}));
  p.nodes.push_back(goal(17));
  p.nodes.push_back(goal(18));
  return p;
}

}  // namespace kvp::client::test
