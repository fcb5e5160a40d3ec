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
