#include "server/core/plan_export.h"

#include <algorithm>

namespace kvp::server::core {

namespace k = kvp::knowledge;

namespace {

std::vector<int> children(const k::PlanNode& n) {
  switch (n.kind) {
    case k::PlanNode::Kind::kStep:
      return {n.next};
    case k::PlanNode::Kind::kBranch: {
      std::vector<int> out;
      if (n.if_true >= 0) out.push_back(n.if_true);
      if (n.if_false >= 0) out.push_back(n.if_false);
      return out;
    }
    case k::PlanNode::Kind::kGoal:
      return {};
  }
  return {};
}

// What a sensing action senses: the first atom it adds to Kw, else the first term to Kv.
std::string sensed_by(const k::Task& task, const k::GroundAction& a) {
  for (const auto& e : a.effects) {
    if (e.kind == k::EffectKind::kAddKw) return task.atom_name(e.id);
  }
  for (const auto& e : a.effects) {
    if (e.kind == k::EffectKind::kAddKv) return task.term_name(e.id);
  }
  return "";
}

}  // namespace

std::vector<Node> export_plan(const k::Task& task, const k::PlanTree& plan,
                              const std::map<std::string, Role>& roles) {
  const auto& nodes = plan.nodes();
  if (plan.empty()) return {};
  // Reverse post-order of a depth-first walk is a topological order of the DAG.
  std::vector<int> order;
  std::vector<uint8_t> seen(nodes.size(), 0);
  std::vector<std::pair<int, size_t>> stack{{plan.root(), 0}};
  seen[plan.root()] = 1;
  while (!stack.empty()) {
    auto& [node, next_child] = stack.back();
    const auto kids = children(nodes[node]);
    if (next_child < kids.size()) {
      const int c = kids[next_child++];
      if (!seen[c]) {
        seen[c] = 1;
        stack.push_back({c, 0});
      }
      continue;
    }
    order.push_back(node);
    stack.pop_back();
  }
  std::reverse(order.begin(), order.end());
  std::vector<uint32_t> index(nodes.size(), 0);
  for (size_t i = 0; i < order.size(); ++i) index[order[i]] = static_cast<uint32_t>(i);

  std::vector<Node> out;
  out.reserve(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const auto& n = nodes[order[i]];
    Node o;
    o.step_id = static_cast<uint32_t>(i + 1);
    switch (n.kind) {
      case k::PlanNode::Kind::kStep: {
        const auto& a = task.actions()[n.action];
        o.kind = Node::Kind::kAction;
        o.action = a.name;
        for (auto arg : a.args) o.arguments.push_back(task.object_name(arg));
        auto role = roles.find(a.name);
        o.role = role == roles.end() ? Role::kNone : role->second;
        o.sensed = sensed_by(task, a);
        o.payloads = n.payloads;
        o.edges.push_back({{}, index[n.next]});
        break;
      }
      case k::PlanNode::Kind::kBranch:
        o.kind = Node::Kind::kBranch;
        o.sensed = task.atom_name(n.atom);
        if (n.if_true >= 0) o.edges.push_back({{OutcomeKind::kBool, true, ""}, index[n.if_true]});
        if (n.if_false >= 0) {
          o.edges.push_back({{OutcomeKind::kBool, false, ""}, index[n.if_false]});
        }
        break;
      case k::PlanNode::Kind::kGoal:
        o.kind = Node::Kind::kGoal;
        break;
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace kvp::server::core
