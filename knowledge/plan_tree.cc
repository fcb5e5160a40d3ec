#include "knowledge/plan_tree.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>

namespace kvp::knowledge {

TreeSize PlanTree::tree_size() const {
  TreeSize s;
  s.stored_nodes = static_cast<long>(nodes_.size());
  for (const auto& n : nodes_) {
    if (n.kind == PlanNode::Kind::kStep) ++s.stored_steps;
    if (n.kind == PlanNode::Kind::kBranch) ++s.stored_branches;
  }
  if (root_ < 0) return s;
  struct Agg {
    double steps = 0, branches = 0, leaves = 0;
    int depth = 0;
    bool done = false;
  };
  std::vector<Agg> memo(nodes_.size());
  std::function<const Agg&(int)> go = [&](int i) -> const Agg& {
    Agg& a = memo[i];
    if (a.done) return a;
    const PlanNode& n = nodes_[i];
    Agg r;
    if (n.kind == PlanNode::Kind::kGoal) {
      r.leaves = 1;
    } else if (n.kind == PlanNode::Kind::kStep) {
      if (n.next >= 0) r = go(n.next);
      r.steps += 1;
      r.depth += 1;
    } else {
      for (int c : {n.if_true, n.if_false}) {
        if (c < 0) continue;
        const Agg& x = go(c);
        r.steps += x.steps;
        r.branches += x.branches;
        r.leaves += x.leaves;
        r.depth = std::max(r.depth, x.depth);
      }
      r.branches += 1;
    }
    r.done = true;
    memo[i] = r;
    return memo[i];
  };
  const Agg& a = go(root_);
  s.steps = a.steps;
  s.branches = a.branches;
  s.leaves = a.leaves;
  s.max_depth_steps = a.depth;
  return s;
}

std::vector<ActionId> PlanTree::first_path() const {
  std::vector<ActionId> out;
  int i = root_;
  while (i >= 0) {
    const PlanNode& n = nodes_[i];
    if (n.kind == PlanNode::Kind::kGoal) break;
    if (n.kind == PlanNode::Kind::kStep) {
      out.push_back(n.action);
      i = n.next;
    } else {
      i = n.if_true >= 0 ? n.if_true : n.if_false;
    }
  }
  return out;
}

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\r':
        o += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          o += fmt::format("\\u{:04x}", c);
        else
          o += c;
    }
  }
  return o + "\"";
}

namespace {
std::vector<int> in_degrees(const PlanTree& p) {
  std::vector<int> deg(p.nodes().size(), 0);
  for (const auto& n : p.nodes())
    for (int c : {n.next, n.if_true, n.if_false})
      if (c >= 0) ++deg[c];
  if (p.root() >= 0) ++deg[p.root()];
  return deg;
}
}  // namespace

std::string to_text(const Task& task, const PlanTree& plan) {
  if (plan.empty()) return "(no plan)\n";
  std::vector<int> deg = in_degrees(plan);
  std::vector<int> label(plan.nodes().size(), 0);
  int next_label = 1;
  std::string out;
  // Explicit stack (long plans must not recurse deeply). header: 0 node, 1 "if true:",
  // 2 "if false:".
  struct Item {
    int node;
    int indent;
    int header;
  };
  std::vector<Item> stack{{plan.root(), 0, 0}};
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    std::string pad(it.indent * 2, ' ');
    if (it.header != 0) {
      out += pad + (it.header == 1 ? "if true:\n" : "if false:\n");
      continue;
    }
    if (it.node < 0) {
      out += pad + "(outcome impossible)\n";
      continue;
    }
    const PlanNode& n = plan.nodes()[it.node];
    if (n.kind == PlanNode::Kind::kGoal) {
      out += pad + "goal\n";
      continue;
    }
    if (label[it.node] != 0) {
      out += fmt::format("{}-> see {}\n", pad, label[it.node]);
      continue;
    }
    label[it.node] = next_label++;
    std::string tag = fmt::format("{}{} ", label[it.node], deg[it.node] > 1 ? ":" : ".");
    if (n.kind == PlanNode::Kind::kStep) {
      out += pad + tag + task.action_name(n.action) + "\n";
      stack.push_back({n.next, it.indent, 0});
    } else {
      out += pad + tag + "branch on " + task.atom_name(n.atom) + "\n";
      stack.push_back({n.if_false, it.indent + 2, 0});
      stack.push_back({-1, it.indent + 1, 2});
      stack.push_back({n.if_true, it.indent + 2, 0});
      stack.push_back({-1, it.indent + 1, 1});
    }
  }
  return out;
}

std::string to_dot(const Task& task, const PlanTree& plan) {
  auto dot_quote = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      o += c;
    }
    return o + "\"";
  };
  std::string out = "digraph plan {\n";
  for (size_t i = 0; i < plan.nodes().size(); ++i) {
    const PlanNode& n = plan.nodes()[i];
    switch (n.kind) {
      case PlanNode::Kind::kGoal:
        out += fmt::format("  {} [label=\"Goal!\" peripheries=2];\n", i);
        break;
      case PlanNode::Kind::kStep:
        out += fmt::format("  {} [label={}];\n", i, dot_quote(task.action_name(n.action)));
        if (n.next >= 0) out += fmt::format("  {} -> {};\n", i, n.next);
        break;
      case PlanNode::Kind::kBranch:
        out += fmt::format("  {} [label={} shape=box];\n", i, dot_quote(task.atom_name(n.atom)));
        if (n.if_true >= 0) out += fmt::format("  {} -> {} [label=\"true\"];\n", i, n.if_true);
        if (n.if_false >= 0) out += fmt::format("  {} -> {} [label=\"false\"];\n", i, n.if_false);
        break;
    }
  }
  return out + "}\n";
}

}  // namespace kvp::knowledge
