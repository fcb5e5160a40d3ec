#include "server/shell/core_planner.h"

#include <fmt/format.h>

#include "server/core/motion_payload.h"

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

std::expected<msg::Motion, std::string> motion_from_payload(const std::string& payload) {
  msg::Motion motion;
  size_t begin = 0;
  while (begin <= payload.size()) {
    const size_t end = std::min(payload.find(';', begin), payload.size());
    const std::string_view part(payload.data() + begin, end - begin);
    begin = end + 1;
    if (!core::is_motion_payload(part)) continue;
    auto m = core::decode_motion(part);
    if (!m) return std::unexpected(m.error());
    motion.joints.joint_names = m->joint_names;
    for (const auto& p : m->arm) motion.joints.points.push_back({p.t, p.q, {}});
    for (const auto& p : m->base) {
      motion.base.push_back({p.t, {p.q.at(0), p.q.at(1), p.q.at(2)}});
    }
    // Without a base path the base's goal pose is the one point, reached when the arm's
    // motion ends (agents read the last base point as where the step leaves the base).
    if (m->base.empty()) {
      const double t = m->arm.empty() ? 0.0 : m->arm.back().t;
      motion.base.push_back({t, {m->base_goal.x, m->base_goal.y, m->base_goal.yaw}});
    }
    break;  // one motion per step
  }
  return motion;
}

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
    auto motion = motion_from_payload(n.payload);
    if (!motion) {
      // An oracle bug must not reach a robot: the whole plan is refused.
      msg::Plan refused;
      refused.status = msg::PlanStatus::kInvalid;
      refused.reason = fmt::format("internal error: the motion of step {} ({}): {}", n.step_id,
                                   n.action, motion.error());
      refused.planning_time = plan.planning_time;
      return refused;
    }
    w.motion = std::move(*motion);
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
