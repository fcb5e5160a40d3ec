#include "server/shell/core_planner.h"

namespace kvp::server {

core::Outcome to_core(const msg::Outcome& o) {
  return {static_cast<core::OutcomeKind>(o.kind), o.flag, o.value};
}

namespace {
msg::Outcome to_wire(const core::Outcome& o) {
  return {static_cast<msg::OutcomeKind>(o.kind), o.flag, o.value};
}

msg::PlanStatus to_wire(core::Status s) {
  switch (s) {
    case core::Status::kSolved:
      return msg::PlanStatus::kSolved;
    case core::Status::kUnsolvable:
      return msg::PlanStatus::kUnsolvable;
    case core::Status::kLimit:
      return msg::PlanStatus::kLimit;
    case core::Status::kInvalid:
      return msg::PlanStatus::kInvalid;
    case core::Status::kCanceled:
      return msg::PlanStatus::kCanceled;
  }
  return msg::PlanStatus::kInvalid;
}
}  // namespace

msg::Plan to_wire(const core::Plan& plan) {
  msg::Plan out;
  out.status = to_wire(plan.status);
  out.reason = plan.reason;
  out.planning_time = plan.planning_time;
  for (const auto& n : plan.nodes) {
    msg::PlanNode w;
    w.step_id = n.step_id;
    w.kind = static_cast<msg::NodeKind>(n.kind);
    w.action = n.action;
    w.arguments = n.arguments;
    w.role = static_cast<msg::Role>(n.role);
    w.sensed = n.sensed;
    for (const auto& e : n.edges) w.edges.push_back({to_wire(e.outcome), e.child});
    out.nodes.push_back(std::move(w));
  }
  return out;
}

PlanJobResult CorePlanner::plan(const PlanJob& job, const WorldView&) {
  PlanJobResult result;
  result.request_id = job.request_id;
  result.revision = job.revision;
  core::Request request;
  request.request_id = job.request_id;
  request.domain = job.request.domain;
  request.problem = job.request.problem;
  request.goal = job.request.goal;
  request.time_limit = job.request.options.time_limit;
  request.cancel = job.cancel.get();
  for (const auto& step : job.history) {
    request.history.push_back({step.action, step.arguments, to_core(step.outcome)});
  }
  result.plan = to_wire(core_->plan(request));
  return result;
}

}  // namespace kvp::server
