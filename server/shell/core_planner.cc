#include "server/shell/core_planner.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "idl/msg/validate.h"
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

std::expected<msg::Motion, std::string> motion_from_payloads(
    const std::vector<std::string>& payloads) {
  msg::Motion motion;
  for (const auto& part : payloads) {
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
    auto motion = motion_from_payloads(n.payloads);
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
  for (const auto& o : plan.world_corrections) {
    out.world_overrides.push_back(
        {msg::bounded(o.fact), msg::bounded(o.problem_value), msg::bounded(o.world_value)});
  }
  return out;
}

std::vector<core::SeenObject> seen_objects(const WorldView& world, double within,
                                           const std::vector<std::string>& exclude) {
  std::vector<core::SeenObject> out;
  for (const auto& [source, w] : world) {
    for (const auto& o : w.objects) {
      if (std::find(exclude.begin(), exclude.end(), o.id) != exclude.end()) continue;
      std::string held_by;
      for (const auto& kv : o.attributes) {
        if (kv.key == msg::kHeldByAttribute) held_by = kv.value;
      }
      // A held object moves with the hand: it says what the hand holds, not where it is.
      if (!held_by.empty()) {
        out.push_back({o.id, {}, held_by});
        continue;
      }
      core::SeenObject seen{o.id, {}, {}};
      for (const auto& [other, w2] : world) {
        for (const auto& l : w2.locations) {
          const auto& a = o.pose.position;
          const auto& b = l.pose.position;
          if (std::hypot(a.x - b.x, a.y - b.y, a.z - b.z) <= within) {
            seen.locations.push_back(l.name);
          }
        }
      }
      out.push_back(std::move(seen));  // at no named location: still known not to be held
    }
  }
  return out;
}

namespace {

core::Request core_request(const msg::PlanRequest& wire, const std::vector<ExecutedStep>& history) {
  core::Request request;
  request.request_id = wire.request_id;
  request.domain = wire.domain;
  request.problem = wire.problem;
  request.goal = wire.goal;
  request.time_limit = wire.options.time_limit;
  for (const auto& step : history) {
    request.history.push_back({step.action, step.arguments, to_core(step.outcome)});
  }
  return request;
}

}  // namespace

std::optional<std::string> CorePlanner::world_contradiction(
    const msg::PlanRequest& request, const std::vector<ExecutedStep>& history,
    const std::vector<std::string>& exclude, const WorldView& world) {
  const auto* spec = core_->domain(request.domain);
  // A request planned from its problem alone is never replanned for what the world shows.
  if (spec == nullptr || !spec->uses_world() || request.options.ignore_world) return std::nullopt;
  auto r = core_request(request, history);
  r.seen = seen_objects(world, spec->object_at_within, exclude);
  if (!request.robot_ids.empty()) r.robot_id = request.robot_ids.front();
  return core_->contradiction(r);
}

PlanJobResult CorePlanner::plan(const PlanJob& job, const WorldView& world) {
  PlanJobResult result;
  result.request_id = job.request_id;
  result.client_id = job.client_id;
  result.revision = job.revision;
  core::Request request = core_request(job.request, job.history);
  request.robot_id = job.robot_id;
  request.request_id = job.request_id;
  request.cancel = job.cancel.get();
  const auto* spec = core_->domain(job.request.domain);
  if (spec && spec->uses_world() && !job.request.options.ignore_world) {
    // Plans start from the world as it is, except for what the last step just moved.
    request.seen = seen_objects(
        world, spec->object_at_within,
        job.history.empty() ? std::vector<std::string>{} : job.history.back().arguments);
  }
  result.plan = to_wire(core_->plan(request));
  return result;
}

}  // namespace kvp::server
