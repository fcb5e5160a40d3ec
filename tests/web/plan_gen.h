#pragma once
// Seeded random plans and statuses for kvp-web's tests: trees of actions, sensing actions,
// branch nodes (two outcome edges) and goals, with step ids that are not the node indices.

#include <random>
#include <string>

#include "idl/msg/types.h"

namespace kvp::test::web {

/// A plan of about `steps` nodes (a chain with branches), revision `revision`.
inline msg::Plan random_plan(std::mt19937& rng, const std::string& id, uint32_t revision,
                             size_t steps) {
  msg::Plan p;
  p.request_id = id;
  p.client_id = "gen";
  p.revision = revision;
  p.status = msg::PlanStatus::kSolved;
  std::uniform_int_distribution<int> kind(0, 9);
  const uint32_t base = 100 + static_cast<uint32_t>(rng() % 1000);
  // Build breadth-first: a queue of open leaves each becomes a node.
  std::vector<size_t> open = {0};
  p.nodes.emplace_back();
  while (!open.empty()) {
    const size_t i = open.front();
    open.erase(open.begin());
    auto& n = p.nodes[i];
    n.step_id = base + static_cast<uint32_t>(i) * 3;  // not the index
    n.robot_id = "r1";
    n.role = msg::Role::kArm;
    const int k = kind(rng);
    if (p.nodes.size() + open.size() >= steps) {
      n.kind = msg::NodeKind::kGoal;
      continue;
    }
    if (k == 0) {
      n.kind = msg::NodeKind::kBranch;
      n.sensed = "isSpillable(c" + std::to_string(i) + ")";
      for (bool flag : {true, false}) {
        msg::PlanEdge e;
        e.outcome.kind = msg::OutcomeKind::kBool;
        e.outcome.flag = flag;
        e.child = static_cast<uint32_t>(p.nodes.size());
        p.nodes.emplace_back();
        p.nodes[i].edges.push_back(e);
        open.push_back(e.child);
      }
    } else {
      n.kind = msg::NodeKind::kAction;
      n.action = k == 1 ? "lift" : "move";
      if (k == 1) n.sensed = "isSpillable(c" + std::to_string(i) + ")";
      n.arguments = {"a" + std::to_string(rng() % 10), "b\"<&>" + std::to_string(i)};
      msg::PlanEdge e;
      e.child = static_cast<uint32_t>(p.nodes.size());
      p.nodes.emplace_back();
      p.nodes[i].edges.push_back(e);
      open.push_back(e.child);
    }
  }
  return p;
}

/// A plan shaped like a long execution: a chain of `steps` nodes where every tenth node is a
/// sensing action followed by a branch node whose true edge goes on and whose false edge ends
/// in a goal at once (so the executed path is most of the plan).
inline msg::Plan long_plan(std::mt19937& rng, const std::string& id, uint32_t revision,
                           size_t steps) {
  msg::Plan p;
  p.request_id = id;
  p.client_id = "gen";
  p.revision = revision;
  p.status = msg::PlanStatus::kSolved;
  const uint32_t base = 100 + static_cast<uint32_t>(rng() % 1000);
  auto add = [&](msg::NodeKind k) {
    p.nodes.emplace_back();
    p.nodes.back().kind = k;
    p.nodes.back().step_id = base + static_cast<uint32_t>(p.nodes.size() - 1) * 3;
    p.nodes.back().robot_id = "r1";
    p.nodes.back().role = msg::Role::kArm;
    return p.nodes.size() - 1;
  };
  size_t last = add(msg::NodeKind::kAction);
  p.nodes[last].action = "grasp";
  p.nodes[last].arguments = {"c0", "source"};
  while (p.nodes.size() + 3 < steps) {
    const size_t i = p.nodes.size();
    const bool sensing = i % 10 == 0;
    size_t n = add(msg::NodeKind::kAction);
    p.nodes[n].action = sensing ? "lift" : "move";
    p.nodes[n].arguments = {"c" + std::to_string(i), "t" + std::to_string(rng() % 5)};
    if (sensing) p.nodes[n].sensed = "isSpillable(c" + std::to_string(i) + ")";
    p.nodes[last].edges.push_back({.outcome = {}, .child = static_cast<uint32_t>(n)});
    last = n;
    if (sensing) {
      const size_t b = add(msg::NodeKind::kBranch);
      p.nodes[b].sensed = p.nodes[n].sensed;
      p.nodes[last].edges.push_back({.outcome = {}, .child = static_cast<uint32_t>(b)});
      // The true edge first: the feeder walks first edges.
      const size_t next = add(msg::NodeKind::kAction);
      p.nodes[next].action = "transferUpright";
      p.nodes[next].arguments = {"c" + std::to_string(i), "source", "target"};
      p.nodes[b].edges.push_back({.outcome = {.kind = msg::OutcomeKind::kBool, .flag = true},
                                  .child = static_cast<uint32_t>(next)});
      const size_t g = add(msg::NodeKind::kGoal);
      p.nodes[b].edges.push_back({.outcome = {.kind = msg::OutcomeKind::kBool, .flag = false},
                                  .child = static_cast<uint32_t>(g)});
      last = next;
    }
  }
  const size_t g = add(msg::NodeKind::kGoal);
  p.nodes[last].edges.push_back({.outcome = {}, .child = static_cast<uint32_t>(g)});
  return p;
}

inline msg::ExecutionStatus status_of(const std::string& id, uint32_t slot, msg::RequestState s,
                                      int32_t sec) {
  msg::ExecutionStatus st;
  st.request_id = id;
  st.client_id = "gen";
  st.slot = slot;
  st.revision = 1;
  st.state = s;
  st.stamp = {sec, 0};
  return st;
}

}  // namespace kvp::test::web
