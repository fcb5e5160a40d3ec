#include "server/tools/plan_documents.h"

#include <algorithm>
#include <cmath>

#include "server/core/plan_export.h"
#include "server/shell/core_planner.h"

namespace kvp::server::tools {

namespace k = kvp::knowledge;
using nlohmann::json;

namespace {

constexpr const char* kProducer = "kvp-plan";

msg::PlanStatus wire_status(k::PlanStatus s) {
  switch (s) {
    case k::PlanStatus::kSolved:
      return msg::PlanStatus::kSolved;
    case k::PlanStatus::kUnsolvable:
      return msg::PlanStatus::kUnsolvable;
    case k::PlanStatus::kLimitReached:
      return msg::PlanStatus::kLimit;
    case k::PlanStatus::kInvalidInput:
      break;
  }
  return msg::PlanStatus::kInvalid;
}

msg::PlanStatus wire_status(pddl::PddlStatus s) {
  using S = pddl::PddlStatus;
  switch (s) {
    case S::kSolved:
      return msg::PlanStatus::kSolved;
    case S::kUnsolvable:
      return msg::PlanStatus::kUnsolvable;
    case S::kNoPlanFound:
    case S::kLimit:
      return msg::PlanStatus::kLimit;
    case S::kRejected:
    case S::kInvalidPlan:
      break;
  }
  return msg::PlanStatus::kInvalid;
}

// JSON has no NaN or infinity: such a figure is written as null.
json number(double d) { return std::isfinite(d) ? json(d) : json(nullptr); }

json stats_json(const k::PlannerStats& s) {
  return {{"search_time_s", s.search_time_s},
          {"expanded", s.expanded},
          {"generated", s.generated},
          {"evaluated", s.evaluated},
          {"plan_steps", s.plan_steps},
          {"branch_points", s.branch_points},
          {"tree_steps", number(s.tree_steps)},
          {"tree_leaves", number(s.tree_leaves)},
          {"goal_tiers", s.goal_tiers},
          {"searches", s.searches},
          {"reused", s.reused},
          {"extern_calls", s.extern_calls},
          {"extern_cache_hits", s.extern_cache_hits},
          {"peak_memory_bytes", s.peak_memory_bytes}};
}

// The PDDL tree in the wire's order: reverse post-order of a depth-first walk (children after
// parents). An action's -1 successor (the end of the plan) becomes a goal leaf; a branch's -1
// child is an outcome that cannot happen, and gets no edge.
std::vector<msg::PlanNode> pddl_nodes(const pddl::PlanTree& plan) {
  using Kind = pddl::PlanNode::Kind;
  const int n = static_cast<int>(plan.nodes.size());
  // Node n stands for "the end of the plan".
  auto kids = [&](int i) -> std::vector<int> {
    if (i == n) return {};
    const auto& node = plan.nodes[i];
    if (node.kind == Kind::kAction) return {node.next < 0 ? n : node.next};
    if (node.kind == Kind::kObserve) {
      std::vector<int> out;
      if (node.if_true >= 0) out.push_back(node.if_true);
      if (node.if_false >= 0) out.push_back(node.if_false);
      return out;
    }
    return {};
  };
  std::vector<int> order;
  std::vector<uint8_t> seen(n + 1, 0);
  std::vector<std::pair<int, size_t>> stack{{plan.root < 0 ? n : plan.root, 0}};
  seen[stack.back().first] = 1;
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    const auto c = kids(node);
    if (next < c.size()) {
      const int child = c[next++];
      if (!seen[child]) {
        seen[child] = 1;
        stack.push_back({child, 0});
      }
      continue;
    }
    order.push_back(node);
    stack.pop_back();
  }
  std::reverse(order.begin(), order.end());
  std::vector<uint32_t> index(n + 1, 0);
  for (size_t i = 0; i < order.size(); ++i) index[order[i]] = static_cast<uint32_t>(i);
  std::vector<msg::PlanNode> out;
  for (size_t i = 0; i < order.size(); ++i) {
    msg::PlanNode w;
    w.step_id = static_cast<uint32_t>(i + 1);
    if (order[i] == n || plan.nodes[order[i]].kind == Kind::kGoal) {
      w.kind = msg::NodeKind::kGoal;
    } else if (const auto& node = plan.nodes[order[i]]; node.kind == Kind::kAction) {
      w.kind = msg::NodeKind::kAction;
      w.action = node.action;
      w.arguments = node.args;
      w.edges.push_back({{}, index[kids(order[i])[0]]});
    } else {
      w.kind = msg::NodeKind::kBranch;
      w.sensed = node.label();
      if (node.if_true >= 0) {
        w.edges.push_back({{msg::OutcomeKind::kBool, true, ""}, index[node.if_true]});
      }
      if (node.if_false >= 0) {
        w.edges.push_back({{msg::OutcomeKind::kBool, false, ""}, index[node.if_false]});
      }
    }
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace

schema::PlanDocument kvp_document(const k::Task& task, const k::PlanResult& r) {
  schema::PlanDocument doc;
  doc.producer = kProducer;
  if (r.status == k::PlanStatus::kSolved) {
    core::Plan plan;
    plan.status = core::Status::kSolved;
    plan.nodes = core::export_plan(task, r.plan, {});
    doc.plan = to_wire(plan);  // an undecodable motion makes it PLAN_INVALID with the reason
  } else {
    doc.plan.status = wire_status(r.status);
  }
  if (doc.plan.reason.empty()) doc.plan.reason = r.reason;
  doc.plan.planning_time = r.stats.search_time_s;
  doc.details = {{"planner_status", k::to_string(r.status)}, {"stats", stats_json(r.stats)}};
  return doc;
}

schema::PlanDocument pddl_document(const pddl::PddlSolution& s) {
  schema::PlanDocument doc;
  doc.producer = kProducer;
  doc.plan.status = wire_status(s.status);
  doc.plan.reason = s.reason;
  doc.plan.planning_time = s.times.total_s;
  const bool has_plan =
      s.status == pddl::PddlStatus::kSolved || s.status == pddl::PddlStatus::kInvalidPlan;
  if (has_plan) doc.plan.nodes = pddl_nodes(s.plan);
  if (s.rejection) {
    doc.error = schema::InputError{s.rejection->file, s.rejection->where.line,
                                   s.rejection->where.column, s.rejection->message};
  }
  const auto& t = s.times;
  json validation = nullptr;
  if (s.validation) {
    const auto& v = *s.validation;
    validation = {{"valid", v.valid},
                  {"states_checked", v.states_checked},
                  {"exhaustive", v.exhaustive},
                  {"failure", v.failure ? json(v.failure->to_string()) : json(nullptr)}};
  }
  doc.details = {{"pddl_status", pddl::to_string(s.status)},
                 {"domain", {{"name", s.domain_name}, {"file", s.domain_file}}},
                 {"problem", {{"name", s.problem_name}, {"file", s.problem_file}}},
                 {"notes", s.notes},
                 {"times",
                  {{"load_s", number(t.load_s)},
                   {"ground_s", number(t.ground_s)},
                   {"translate_s", number(t.translate_s)},
                   {"plan_s", number(t.plan_s)},
                   {"validate_s", number(t.validate_s)},
                   {"total_s", number(t.total_s)}}},
                 {"task",
                  {{"atoms", s.task.atoms},
                   {"actions", s.task.actions},
                   {"sensing_actions", s.task.sensing_actions},
                   {"oneofs", s.task.oneofs},
                   {"clauses", s.task.clauses},
                   {"knowledge_actions", s.task.knowledge_actions}}},
                 {"incomplete", s.incomplete},
                 {"stats",
                  {{"expanded", s.expanded},
                   {"generated", s.generated},
                   {"evaluated", s.evaluated},
                   {"reused", s.reused},
                   {"planner_state_bytes", s.planner_state_bytes},
                   {"peak_rss_bytes", s.peak_rss_bytes}}},
                 {"size",
                  {{"nodes", s.size.nodes},
                   {"branch_points", s.size.branch_points},
                   {"tree_steps", number(s.size.tree_steps)},
                   {"tree_branches", number(s.size.tree_branches)},
                   {"depth", s.size.depth}}},
                 {"validation", validation}};
  return doc;
}

schema::PlanDocument input_error_document(const std::string& file, int line, int column,
                                          const std::string& message, const std::string& reason) {
  schema::PlanDocument doc;
  doc.producer = kProducer;
  doc.plan.status = msg::PlanStatus::kInvalid;
  doc.plan.reason = reason;
  doc.error = schema::InputError{file, line, column, message};
  return doc;
}

}  // namespace kvp::server::tools
