#include <fmt/format.h>

#include "client/render.h"
#include "idl/msg/names.h"

namespace kvp::client {
namespace {

// A DOT double-quoted string: quotes and backslashes escaped, newlines as \n.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out + '"';
}

}  // namespace

std::string render_dot(const msg::Plan& plan) {
  std::string out = "digraph plan {\n";
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    if (n.kind == msg::NodeKind::kGoal) {
      out += fmt::format("  {} [label=\"Goal!\", peripheries=2];\n", i);
    } else if (is_branching(n)) {
      out += fmt::format("  {} [label={}, shape=box];\n", i, quoted(node_label(n)));
    } else {
      out += fmt::format("  {} [label={}];\n", i, quoted(node_label(n)));
    }
  }
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    const bool branching = is_branching(n);
    for (const auto& e : n.edges) {
      const std::string label = outcome_label(e.outcome);
      if (branching && !label.empty()) {
        out += fmt::format("  {} -> {} [label={}];\n", i, e.child, quoted(label));
      } else {
        out += fmt::format("  {} -> {};\n", i, e.child);
      }
    }
  }
  out += "}\n";
  return out;
}

}  // namespace kvp::client
