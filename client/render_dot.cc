#include <map>
#include <optional>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "client/render.h"
#include "idl/msg/names.h"
#include "idl/schema/plan_json.h"

namespace kvp::client {
namespace {

// Straight runs longer than this are folded into rows of kFoldRow nodes, read left to right
// then down, so a 31-step sequence is a block of 8 rows rather than a 3000 px strip.
constexpr size_t kFoldLongerThan = 6;
constexpr size_t kFoldRow = 4;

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

// What the status says about the nodes of one plan revision.
struct Execution {
  std::map<uint32_t, const msg::ExecutedStep*> executed;  // step id -> its latest run
  std::map<uint32_t, msg::Outcome> branch_taken;          // branch step id -> outcome
  std::set<uint32_t> current;                             // steps running now
};

Execution execution_of(const msg::Plan& plan, const msg::ExecutionStatus* status) {
  Execution e;
  if (status == nullptr) return e;
  for (const auto& step : status->executed) {
    if (step.revision == plan.revision) e.executed[step.step_id] = &step;
  }
  for (const auto& b : status->branches) {
    if ((b.revision == 0 ? status->revision : b.revision) == plan.revision) {
      e.branch_taken[b.step_id] = b.outcome;
    }
  }
  if (status->revision == plan.revision && !is_terminal(status->state)) {
    for (uint32_t s : status->active_steps) e.current.insert(s);
    if (status->in_flight.command_id != 0) e.current.insert(status->in_flight.step_id);
  }
  return e;
}

// The state class and the fill that shows it without CSS; nullopt: not reached.
std::optional<std::pair<std::string, std::string>> state_style(const msg::PlanNode& n,
                                                               const Execution& e, bool reached) {
  if (e.current.contains(n.step_id)) return std::pair{"kvp-current", "#ffd27f"};
  if (auto it = e.executed.find(n.step_id); it != e.executed.end()) {
    switch (it->second->state) {
      case msg::NodeState::kFailed:
        return std::pair{"kvp-failed", "#f4a6a6"};
      case msg::NodeState::kDone:
        return std::pair{"kvp-executed", "#b9e4b0"};
      case msg::NodeState::kActive:
        return std::pair{"kvp-current", "#ffd27f"};
      default:
        break;
    }
  }
  if (reached) return std::pair{"kvp-executed", "#b9e4b0"};
  return std::nullopt;
}

// Plans with more nodes than this get one line per label (robot/role and what a step senses
// after the action): a browser lays out every line as its own text element, and for a
// 2000-step plan that text layout was most of kvp-web's page load (tests/bench/README.md, web).
constexpr size_t kOneLineLabelsAbove = 500;

std::string label_of(const msg::PlanNode& n, uint32_t revision, const Execution& e, bool one_line) {
  const std::string ref = schema::step_ref(revision, n.step_id);
  if (n.kind == msg::NodeKind::kGoal) return fmt::format("{}  Goal!", ref);
  if (is_branching(n)) return fmt::format("{}  {}?", ref, node_label(n));
  std::string label = fmt::format("{}  {}", ref, node_label(n));
  // The robot that ran the step, where it ran: the plan may have left it to dispatch (fleets),
  // or the request moved to another robot when its first one was lost.
  std::string robot = n.robot_id;
  if (auto it = e.executed.find(n.step_id);
      it != e.executed.end() && !it->second->robot_id.empty()) {
    robot = it->second->robot_id;
  }
  const std::string role = n.role == msg::Role::kNone ? "" : std::string(to_string(n.role));
  const std::string line_break = one_line ? "  " : "\n";
  if (!robot.empty() || !role.empty()) {
    const std::string who = robot + (robot.empty() || role.empty() ? "" : "/") + role;
    label += line_break + (one_line ? "(" + who + ")" : who);
  }
  if (!n.sensed.empty()) label += line_break + "senses " + n.sensed;
  return label;
}

// Index of each node's single parent, when it has exactly one (for straight runs).
std::vector<int> single_parents(const msg::Plan& plan) {
  std::vector<int> parent(plan.nodes.size(), -1);
  std::vector<int> count(plan.nodes.size(), 0);
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    for (const auto& edge : plan.nodes[i].edges) {
      if (edge.child >= plan.nodes.size()) continue;
      count[edge.child] += 1;
      parent[edge.child] = static_cast<int>(i);
    }
  }
  for (size_t i = 0; i < parent.size(); ++i) {
    if (count[i] != 1) parent[i] = -1;
  }
  return parent;
}

// The folding of straight runs: `{rank=same; a; b; c; d}` rows, each row's head tied below
// the previous row's head by an invisible edge (so rows line up on the left), and the edges
// from a row's last node to the next row's head, which must not pull the ranks (constraint
// false) or the rows would become a staircase.
struct Folding {
  std::string rows;
  std::set<size_t> row_ends;  // nodes whose out-edge leads to the next row
};

Folding fold_runs(const msg::Plan& plan) {
  const auto parent = single_parents(plan);
  auto continues = [&](size_t i) {  // node i is followed in its run by its only child
    const auto& n = plan.nodes[i];
    return n.edges.size() == 1 && !is_branching(n) && n.edges.front().child < plan.nodes.size() &&
           parent[n.edges.front().child] == static_cast<int>(i);
  };
  Folding f;
  for (size_t start = 0; start < plan.nodes.size(); ++start) {
    const int p = parent[start];
    if (p >= 0 && continues(static_cast<size_t>(p))) continue;  // not the head of its run
    std::vector<size_t> run{start};
    std::set<size_t> seen{start};
    while (continues(run.back()) &&
           seen.insert(plan.nodes[run.back()].edges.front().child).second) {
      run.push_back(plan.nodes[run.back()].edges.front().child);
    }
    if (run.size() <= kFoldLongerThan) continue;
    for (size_t row = 0; row < run.size(); row += kFoldRow) {
      const size_t end = std::min(run.size(), row + kFoldRow);
      f.rows += "  {rank=same;";
      for (size_t k = row; k < end; ++k) f.rows += fmt::format(" {};", run[k]);
      f.rows += "}\n";
      if (end < run.size()) {
        f.rows += fmt::format("  {} -> {} [style=invis, weight=20];\n", run[row], run[end]);
        f.row_ends.insert(run[end - 1]);
      }
    }
  }
  return f;
}

}  // namespace

std::string render_dot(const msg::Plan& plan, const msg::ExecutionStatus* status) {
  const Execution e = execution_of(plan, status);
  const Folding folding = fold_runs(plan);
  const uint32_t rev = plan.revision;
  std::string out = "digraph plan {\n";
  out += fmt::format(
      "  graph [label={}, labelloc=t, fontname=\"Helvetica\", nodesep=0.3, ranksep=0.35];\n",
      quoted(fmt::format("request {}, revision {}", plan.request_id, rev)));
  out +=
      "  node [fontname=\"Helvetica\", fontsize=11, shape=box, style=\"rounded,filled\", "
      "fillcolor=white];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  // Reached: a branch whose outcome the status names, a goal at the end of a taken edge.
  std::set<size_t> reached;
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    if (is_branching(plan.nodes[i]) && e.branch_taken.contains(plan.nodes[i].step_id)) {
      reached.insert(i);
    }
  }
  auto done = [&](size_t i) {
    if (reached.contains(i)) return true;
    const auto it = e.executed.find(plan.nodes[i].step_id);
    return it != e.executed.end() && it->second->state == msg::NodeState::kDone;
  };
  auto taken = [&](size_t i, const msg::PlanEdge& edge) {
    const auto& n = plan.nodes[i];
    if (is_branching(n)) {
      const auto it = e.branch_taken.find(n.step_id);
      return it != e.branch_taken.end() && (it->second == edge.outcome || n.edges.size() == 1);
    }
    const auto& child = plan.nodes[edge.child];
    return done(i) && (child.kind == msg::NodeKind::kGoal || done(edge.child) ||
                       e.current.contains(child.step_id) || e.executed.contains(child.step_id));
  };
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    for (const auto& edge : plan.nodes[i].edges) {
      if (edge.child < plan.nodes.size() && plan.nodes[edge.child].kind == msg::NodeKind::kGoal &&
          taken(i, edge)) {
        reached.insert(edge.child);
      }
    }
  }
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    std::string cls = fmt::format("kvp-node kvp-{}", node_kind_name(n));
    std::string attrs = fmt::format(
        "label={}", quoted(label_of(n, rev, e, plan.nodes.size() > kOneLineLabelsAbove)));
    if (n.kind == msg::NodeKind::kGoal) attrs += ", shape=ellipse, peripheries=2";
    if (is_branching(n)) attrs += ", shape=diamond, style=filled";
    if (n.kind == msg::NodeKind::kAction && !n.sensed.empty()) {
      attrs += ", peripheries=2, fillcolor=\"#e3eefc\"";  // sensing steps: doubled, blue
    }
    if (auto s = state_style(n, e, reached.contains(i))) {
      cls += " " + s->first;
      attrs += fmt::format(", fillcolor=\"{}\"", s->second);
      if (s->first == "kvp-current") attrs += ", penwidth=3";
    }
    out += fmt::format("  {} [id=\"r{}-s{}\", class=\"{}\", {}];\n", i, rev, n.step_id, cls, attrs);
  }
  std::map<std::pair<uint32_t, uint32_t>, int> edge_ids;
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    const bool branching = is_branching(n);
    for (const auto& edge : n.edges) {
      if (edge.child >= plan.nodes.size()) continue;
      const uint32_t to = plan.nodes[edge.child].step_id;
      const int dup = edge_ids[{n.step_id, to}]++;
      std::string id = fmt::format("r{}-e{}-{}", rev, n.step_id, to);
      if (dup > 0) id += fmt::format("-{}", dup + 1);
      const bool is_taken = taken(i, edge);
      std::string attrs =
          fmt::format("id=\"{}\", class=\"kvp-edge{}\"", id, is_taken ? " kvp-taken" : "");
      const std::string label = outcome_label(edge.outcome);
      if (branching && !label.empty()) attrs += fmt::format(", label={}", quoted(label));
      if (is_taken) attrs += ", penwidth=2.5, color=\"#2e7d32\"";
      if (folding.row_ends.contains(i)) attrs += ", constraint=false";
      out += fmt::format("  {} -> {} [{}];\n", i, edge.child, attrs);
    }
  }
  out += folding.rows;
  out += "}\n";
  return out;
}

}  // namespace kvp::client
