#include "knowledge/pddl/plan_tree.h"

#include <fmt/core.h>

namespace kvp::pddl {
namespace {

std::string dot_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::string PlanNode::label() const {
  if (kind == Kind::kGoal) return "goal";
  std::string s = "(" + action;
  for (const std::string& a : args) s += " " + a;
  return s + ")";
}

int PlanTree::add_goal() {
  nodes.push_back(PlanNode{});
  nodes.back().id = fmt::format("n{}", nodes.size() - 1);
  if (root < 0) root = static_cast<int>(nodes.size()) - 1;
  return static_cast<int>(nodes.size()) - 1;
}

int PlanTree::add_action(std::string name, std::vector<std::string> args, int next) {
  const int i = add_goal();
  PlanNode& n = nodes[static_cast<std::size_t>(i)];
  n.kind = PlanNode::Kind::kAction;
  n.action = std::move(name);
  n.args = std::move(args);
  n.next = next;
  return i;
}

int PlanTree::add_observe(std::string name, std::vector<std::string> args, int if_true,
                          int if_false) {
  const int i = add_action(std::move(name), std::move(args));
  PlanNode& n = nodes[static_cast<std::size_t>(i)];
  n.kind = PlanNode::Kind::kObserve;
  n.if_true = if_true;
  n.if_false = if_false;
  return i;
}

std::string PlanTree::to_dot() const {
  std::string out = "digraph plan {\n";
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const PlanNode& n = nodes[i];
    switch (n.kind) {
      case PlanNode::Kind::kGoal:
        out += fmt::format("  n{} [label=\"Goal!\", peripheries=2];\n", i);
        break;
      case PlanNode::Kind::kAction:
        out += fmt::format("  n{} [label=\"{}\"];\n", i, dot_escape(n.label()));
        break;
      case PlanNode::Kind::kObserve:
        out += fmt::format("  n{} [label=\"{}\", shape=box];\n", i, dot_escape(n.label()));
        break;
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const PlanNode& n = nodes[i];
    if (n.kind == PlanNode::Kind::kAction && n.next >= 0) {
      out += fmt::format("  n{} -> n{};\n", i, n.next);
    } else if (n.kind == PlanNode::Kind::kObserve) {
      if (n.if_true >= 0) out += fmt::format("  n{} -> n{} [label=\"true\"];\n", i, n.if_true);
      if (n.if_false >= 0) out += fmt::format("  n{} -> n{} [label=\"false\"];\n", i, n.if_false);
    }
  }
  return out + "}\n";
}

}  // namespace kvp::pddl
