#include <set>

#include <fmt/format.h>

#include "client/render.h"
#include "idl/msg/names.h"
#include "idl/schema/plan_json.h"

namespace kvp::client {
namespace {

struct TextWriter {
  const msg::Plan& plan;
  std::string out;
  std::set<uint32_t> printed;

  void line(int depth, const std::string& text) {
    out.append(static_cast<size_t>(depth) * 2, ' ');
    out += text;
    out += '\n';
  }

  // Prints the chain starting at `index`, recursing into branches.
  void chain(uint32_t index, int depth) {
    for (;;) {
      if (index >= plan.nodes.size()) return;
      const auto& node = plan.nodes[index];
      if (!printed.insert(index).second) {
        line(depth, fmt::format("-> [{}]", schema::step_ref(plan.revision, node.step_id)));
        return;
      }
      if (node.kind == msg::NodeKind::kGoal) {
        line(depth, fmt::format("[{}] Goal!", schema::step_ref(plan.revision, node.step_id)));
        return;
      }
      std::string text = node_text(node, plan.revision);
      line(depth, text);
      if (node.edges.empty()) return;
      if (!is_branching(node)) {
        index = node.edges.front().child;
        continue;
      }
      for (const auto& edge : node.edges) {
        const std::string label = outcome_label(edge.outcome);
        line(depth + 1, (label.empty() ? std::string("otherwise") : label) + ":");
        chain(edge.child, depth + 2);
      }
      return;
    }
  }
};

}  // namespace

std::string node_text(const msg::PlanNode& node, uint32_t revision) {
  const std::string ref = schema::step_ref(revision, node.step_id);
  if (node.kind == msg::NodeKind::kBranch) {
    return fmt::format("[{}] branch on {}", ref, node_label(node));
  }
  std::string text = fmt::format("[{}] {}", ref, node_label(node));
  if (node.kind == msg::NodeKind::kGoal) return text;
  if (!node.robot_id.empty() && node.role != msg::Role::kNone) {
    text += fmt::format("  ({}/{})", node.robot_id, to_string(node.role));
  } else if (!node.robot_id.empty() || node.role != msg::Role::kNone) {
    // Plan-only requests may leave the robot to be chosen at execution time.
    text += fmt::format("  ({})", node.robot_id.empty() ? to_string(node.role) : node.robot_id);
  }
  if (!node.sensed.empty()) text += fmt::format("  senses {}", node.sensed);
  return text;
}

std::string node_label(const msg::PlanNode& node) {
  if (node.kind == msg::NodeKind::kGoal) return "Goal!";
  if (node.kind == msg::NodeKind::kBranch && !node.sensed.empty()) return node.sensed;
  std::string s = node.action;
  for (const auto& a : node.arguments) s += " " + a;
  return s;
}

const char* node_kind_name(const msg::PlanNode& node) {
  if (node.kind == msg::NodeKind::kGoal) return "goal";
  if (is_branching(node)) return "branch";
  return node.sensed.empty() ? "action" : "sensing";
}

bool is_branching(const msg::PlanNode& node) {
  if (node.kind == msg::NodeKind::kBranch || node.edges.size() > 1) return true;
  return !node.edges.empty() && node.edges.front().outcome.kind != msg::OutcomeKind::kNone;
}

std::string render_world_overrides(const msg::Plan& plan) {
  if (plan.world_overrides.empty()) return "";
  std::string out = fmt::format(
      "the world state replaced {} fact{} of the problem (kvp plan --no-world plans without):\n",
      plan.world_overrides.size(), plan.world_overrides.size() == 1 ? "" : "s");
  for (const auto& o : plan.world_overrides) {
    out += fmt::format("  {}: problem {}, world {}\n", o.fact, o.problem_value, o.world_value);
  }
  return out;
}

std::string render_text(const msg::Plan& plan) {
  TextWriter w{plan, {}, {}};
  w.out =
      fmt::format("plan for {} (revision {}, {}, {} nodes, planned in {:.3f} s)\n", plan.request_id,
                  plan.revision, to_string(plan.status), plan.nodes.size(), plan.planning_time);
  if (!plan.reason.empty()) w.out += fmt::format("reason: {}\n", plan.reason);
  w.out += render_world_overrides(plan);
  if (!plan.nodes.empty()) w.chain(0, 0);
  return w.out;
}

}  // namespace kvp::client
