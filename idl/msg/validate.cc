#include "idl/msg/validate.h"

#include <cmath>

#include <fmt/format.h>

namespace kvp::msg {
namespace {

std::unexpected<std::string> bad(std::string_view field, std::string_view why) {
  return std::unexpected(fmt::format("{}: {}", field, why));
}

template <class E>
Valid check_enum(E value, uint8_t max, std::string_view field) {
  const auto raw = static_cast<uint8_t>(value);
  if (raw > max) return bad(field, fmt::format("{} is out of range (0..{})", raw, max));
  return {};
}

Valid check_text(const std::string& text, size_t max, std::string_view field) {
  if (text.size() > max) {
    return bad(field, fmt::format("{} bytes, larger than the limit of {} ({})", text.size(), max,
                                  excerpt(text)));
  }
  return {};
}

Valid check_id(const std::string& id, std::string_view field) {
  if (id.empty()) return bad(field, "must not be empty");
  return check_text(id, kMaxIdBytes, field);
}

template <class Seq>
Valid check_count(const Seq& seq, size_t max, std::string_view field) {
  if (seq.size() > max) {
    return bad(field, fmt::format("{} elements, more than the limit of {}", seq.size(), max));
  }
  return {};
}

Valid check_names(const std::vector<std::string>& names, size_t max, std::string_view field) {
  if (names.size() > max) {
    return bad(field, fmt::format("{} elements, more than the limit of {}", names.size(), max));
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i].size() > kMaxIdBytes) {
      return check_text(names[i], kMaxIdBytes, fmt::format("{}[{}]", field, i));
    }
  }
  return {};
}

Valid check_dependencies(const std::vector<WorldDependency>& deps, size_t max,
                         std::string_view field) {
  if (deps.size() > max) {
    return bad(field, fmt::format("{} elements, more than the limit of {}", deps.size(), max));
  }
  for (size_t i = 0; i < deps.size(); ++i) {
    if (auto ok = check_id(deps[i].source_id, fmt::format("{}[{}].source_id", field, i)); !ok) {
      return ok;
    }
  }
  return {};
}

Valid check_finite(double v, std::string_view field) {
  if (!std::isfinite(v)) return bad(field, "is not finite");
  return {};
}

Valid check_pose(const Pose& p, std::string_view field) {
  const double vals[] = {p.position.x,    p.position.y,    p.position.z,   p.orientation.x,
                         p.orientation.y, p.orientation.z, p.orientation.w};
  for (double v : vals) {
    if (!std::isfinite(v)) return bad(field, "has a NaN or infinite component");
  }
  const auto& q = p.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(norm - 1.0) > 1e-3) {
    return bad(field, fmt::format("orientation is not a unit quaternion (norm {:.6f})", norm));
  }
  return {};
}

Valid check_pose2d(const Pose2D& p, std::string_view field) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    return bad(field, "has a NaN or infinite component");
  }
  return {};
}

Valid check_outcome(const Outcome& o, std::string_view field) {
  if (auto ok = check_text(o.value, kMaxIdBytes, fmt::format("{}.value", field)); !ok) return ok;
  return check_enum(o.kind, kOutcomeKindMax, fmt::format("{}.kind", field));
}

Valid check_motion(const Motion& m, std::string_view field) {
  const size_t n = m.joints.joint_names.size();
  if (auto ok = check_names(m.joints.joint_names, kMaxJoints, fmt::format("{}.joints", field));
      !ok) {
    return ok;
  }
  if (auto ok = check_count(m.joints.points, kMaxTrajectoryPoints,
                            fmt::format("{}.joints.points", field));
      !ok) {
    return ok;
  }
  if (auto ok = check_count(m.base, kMaxTrajectoryPoints, fmt::format("{}.base", field)); !ok) {
    return ok;
  }
  double last = -1;
  for (size_t i = 0; i < m.joints.points.size(); ++i) {
    const auto& p = m.joints.points[i];
    const auto where = fmt::format("{}.joints.points[{}]", field, i);
    if (p.positions.size() != n) {
      return bad(where, fmt::format("has {} positions for {} joints", p.positions.size(), n));
    }
    if (!p.velocities.empty() && p.velocities.size() != n) {
      return bad(where, fmt::format("has {} velocities for {} joints", p.velocities.size(), n));
    }
    if (!std::isfinite(p.time_from_start) || p.time_from_start < last) {
      return bad(where, "time_from_start is not finite and non-decreasing");
    }
    last = p.time_from_start;
    for (double v : p.positions) {
      if (!std::isfinite(v)) return bad(where, "has a non-finite position");
    }
  }
  last = -1;
  for (size_t i = 0; i < m.base.size(); ++i) {
    const auto where = fmt::format("{}.base[{}]", field, i);
    if (auto ok = check_pose2d(m.base[i].pose, where); !ok) return ok;
    if (!std::isfinite(m.base[i].time_from_start) || m.base[i].time_from_start < last) {
      return bad(where, "time_from_start is not finite and non-decreasing");
    }
    last = m.base[i].time_from_start;
  }
  return {};
}

#define KVP_TRY(expr)              \
  do {                             \
    if (auto ok_ = (expr); !ok_) { \
      return ok_;                  \
    }                              \
  } while (0)

}  // namespace

std::string excerpt(std::string_view text, size_t max_bytes) {
  if (text.size() <= max_bytes) return fmt::format("'{}'", text);
  size_t cut = max_bytes;
  // Do not cut a UTF-8 sequence: back up over continuation bytes.
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return fmt::format("'{}...' ({} bytes)", text.substr(0, cut), text.size());
}

std::string bounded(std::string text, size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  const std::string tail = fmt::format("... ({} bytes)", text.size());
  size_t cut = max_bytes > tail.size() ? max_bytes - tail.size() : 0;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  text.resize(cut);
  return text + tail;
}

Valid validate(const WorldState& m) {
  KVP_TRY(check_id(m.source_id, "world_state.source_id"));
  KVP_TRY(check_count(m.objects, kMaxWorldObjects, "world_state.objects"));
  KVP_TRY(check_count(m.robots, kMaxWorldObjects, "world_state.robots"));
  KVP_TRY(check_count(m.locations, kMaxWorldObjects, "world_state.locations"));
  KVP_TRY(check_dependencies(m.includes, kMaxIncludes, "world_state.includes"));
  for (size_t i = 0; i < m.objects.size(); ++i) {
    const auto& o = m.objects[i];
    KVP_TRY(check_id(o.id, fmt::format("world_state.objects[{}].id", i)));
    KVP_TRY(check_text(o.type, kMaxIdBytes, fmt::format("world_state.objects[{}].type", i)));
    KVP_TRY(check_text(o.shape, kMaxReasonBytes, fmt::format("world_state.objects[{}].shape", i)));
    KVP_TRY(check_count(o.attributes, kMaxAttributes,
                        fmt::format("world_state.objects[{}].attributes", i)));
    for (const auto& a : o.attributes) {
      KVP_TRY(check_text(a.key, kMaxIdBytes, fmt::format("world_state.objects[{}] key", i)));
      KVP_TRY(check_text(a.value, kMaxReasonBytes,
                         fmt::format("world_state.objects[{}].{}", i, excerpt(a.key, 32))));
    }
    KVP_TRY(check_pose(o.pose, fmt::format("world_state.objects[{}] ({}).pose", i, o.id)));
  }
  for (size_t i = 0; i < m.robots.size(); ++i) {
    const auto& r = m.robots[i];
    KVP_TRY(check_id(r.id, fmt::format("world_state.robots[{}].id", i)));
    KVP_TRY(check_pose2d(r.base_pose, fmt::format("world_state.robots[{}].base_pose", i)));
    KVP_TRY(check_names(r.joint_names, kMaxJoints,
                        fmt::format("world_state.robots[{}].joint_names", i)));
    if (r.joint_names.size() != r.joint_positions.size()) {
      return bad(fmt::format("world_state.robots[{}]", i), "joint names and positions differ");
    }
    for (double v : r.joint_positions) {
      KVP_TRY(check_finite(v, fmt::format("world_state.robots[{}].joint_positions", i)));
    }
  }
  for (size_t i = 0; i < m.locations.size(); ++i) {
    KVP_TRY(check_id(m.locations[i].name, fmt::format("world_state.locations[{}].name", i)));
    KVP_TRY(check_pose(m.locations[i].pose, fmt::format("world_state.locations[{}].pose", i)));
  }
  return {};
}

Valid validate(const PlanRequest& m) {
  KVP_TRY(check_id(m.request_id, "plan_request.request_id"));
  KVP_TRY(check_id(m.client_id, "plan_request.client_id"));
  KVP_TRY(check_id(m.domain, "plan_request.domain"));
  if (m.problem.empty() && m.goal.empty()) {
    return bad("plan_request", "needs a problem or a goal");
  }
  KVP_TRY(check_text(m.problem, kMaxTextBytes, "plan_request.problem"));
  KVP_TRY(check_text(m.goal, kMaxTextBytes, "plan_request.goal"));
  KVP_TRY(check_count(m.robot_ids, kMaxRobotIds, "plan_request.robot_ids"));
  for (size_t i = 0; i < m.robot_ids.size(); ++i) {
    KVP_TRY(check_id(m.robot_ids[i], fmt::format("plan_request.robot_ids[{}]", i)));
  }
  if (!std::isfinite(m.options.time_limit) || m.options.time_limit < 0) {
    return bad("plan_request.options.time_limit", "must be finite and >= 0");
  }
  KVP_TRY(check_enum(m.options.mode, kModeMax, "plan_request.options.mode"));
  return {};
}

Valid validate(const Plan& m) {
  KVP_TRY(check_id(m.request_id, "plan.request_id"));
  KVP_TRY(check_text(m.client_id, kMaxIdBytes, "plan.client_id"));
  KVP_TRY(check_enum(m.status, kPlanStatusMax, "plan.status"));
  KVP_TRY(check_text(m.reason, kMaxReasonBytes, "plan.reason"));
  KVP_TRY(check_count(m.nodes, kMaxPlanNodes, "plan.nodes"));
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const auto& n = m.nodes[i];
    const auto where = fmt::format("plan.nodes[{}]", i);
    KVP_TRY(check_enum(n.kind, kNodeKindMax, where + ".kind"));
    KVP_TRY(check_enum(n.role, kRoleMax, where + ".role"));
    KVP_TRY(check_motion(n.motion, where + ".motion"));
    KVP_TRY(check_text(n.action, kMaxIdBytes, where + ".action"));
    KVP_TRY(check_names(n.arguments, kMaxArguments, where + ".arguments"));
    KVP_TRY(check_text(n.robot_id, kMaxIdBytes, where + ".robot_id"));
    KVP_TRY(check_text(n.sensed, kMaxReasonBytes, where + ".sensed"));
    KVP_TRY(check_count(n.edges, kMaxEdges, where + ".edges"));
    if (n.kind == NodeKind::kGoal && !n.edges.empty()) return bad(where, "a goal has no edges");
    if (n.kind == NodeKind::kAction && n.edges.size() != 1) {
      return bad(where, fmt::format("an action has one edge, not {}", n.edges.size()));
    }
    if (n.kind == NodeKind::kBranch && (n.edges.empty() || n.sensed.empty())) {
      return bad(where, "a branch needs edges and the sensed formula it decides on");
    }
    for (size_t e = 0; e < n.edges.size(); ++e) {
      KVP_TRY(check_outcome(n.edges[e].outcome, fmt::format("{}.edges[{}].outcome", where, e)));
      // Children come after their parent: the tree is acyclic by construction.
      if (n.edges[e].child <= i || n.edges[e].child >= m.nodes.size()) {
        return bad(fmt::format("{}.edges[{}].child", where, e),
                   fmt::format("{} is not a later node", n.edges[e].child));
      }
    }
  }
  KVP_TRY(check_count(m.world_overrides, kMaxPlanNodes, "plan.world_overrides"));
  for (size_t i = 0; i < m.world_overrides.size(); ++i) {
    const auto& o = m.world_overrides[i];
    const auto where = fmt::format("plan.world_overrides[{}]", i);
    KVP_TRY(check_text(o.fact, kMaxReasonBytes, where + ".fact"));
    KVP_TRY(check_text(o.problem_value, kMaxReasonBytes, where + ".problem_value"));
    KVP_TRY(check_text(o.world_value, kMaxReasonBytes, where + ".world_value"));
  }
  return {};
}

Valid validate(const StepCommand& m) {
  KVP_TRY(check_id(m.robot_id, "step_command.robot_id"));
  KVP_TRY(check_enum(m.role, kRoleMax, "step_command.role"));
  KVP_TRY(check_enum(m.kind, kCommandKindMax, "step_command.kind"));
  if (m.command_id == 0) return bad("step_command.command_id", "must not be 0");
  KVP_TRY(check_id(m.request_id, "step_command.request_id"));
  if (m.kind == CommandKind::kExecute) KVP_TRY(check_id(m.action, "step_command.action"));
  KVP_TRY(check_text(m.action, kMaxIdBytes, "step_command.action"));
  KVP_TRY(check_names(m.arguments, kMaxArguments, "step_command.arguments"));
  KVP_TRY(check_dependencies(m.depends_on, kMaxDependencies, "step_command.depends_on"));
  KVP_TRY(check_motion(m.motion, "step_command.motion"));
  return {};
}

Valid validate(const StepResult& m) {
  KVP_TRY(check_id(m.robot_id, "step_result.robot_id"));
  KVP_TRY(check_enum(m.role, kRoleMax, "step_result.role"));
  if (m.command_id == 0) return bad("step_result.command_id", "must not be 0");
  KVP_TRY(check_enum(m.state, kStepStateMax, "step_result.state"));
  KVP_TRY(check_outcome(m.outcome, "step_result.outcome"));
  KVP_TRY(check_text(m.request_id, kMaxIdBytes, "step_result.request_id"));
  KVP_TRY(check_text(m.reason, kMaxReasonBytes, "step_result.reason"));
  KVP_TRY(check_text(m.effect.source_id, kMaxIdBytes, "step_result.effect.source_id"));
  if (!std::isfinite(m.progress) || m.progress < 0 || m.progress > 1) {
    return bad("step_result.progress", "must be within 0..1");
  }
  return {};
}

Valid validate(const ExecutionStatus& m) {
  KVP_TRY(check_id(m.request_id, "execution_status.request_id"));
  KVP_TRY(check_text(m.client_id, kMaxIdBytes, "execution_status.client_id"));
  KVP_TRY(check_enum(m.state, kRequestStateMax, "execution_status.state"));
  KVP_TRY(check_text(m.reason, kMaxReasonBytes, "execution_status.reason"));
  KVP_TRY(check_text(m.robot_id, kMaxIdBytes, "execution_status.robot_id"));
  KVP_TRY(check_count(m.nodes, kMaxPlanNodes, "execution_status.nodes"));
  KVP_TRY(check_count(m.branches, kMaxPlanNodes, "execution_status.branches"));
  KVP_TRY(check_count(m.active_steps, kMaxPlanNodes, "execution_status.active_steps"));
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    KVP_TRY(check_enum(m.nodes[i].state, kNodeStateMax,
                       fmt::format("execution_status.nodes[{}].state", i)));
  }
  for (size_t i = 0; i < m.branches.size(); ++i) {
    KVP_TRY(check_outcome(m.branches[i].outcome,
                          fmt::format("execution_status.branches[{}].outcome", i)));
  }
  if (!std::isfinite(m.progress) || m.progress < 0 || m.progress > 1) {
    return bad("execution_status.progress", "must be within 0..1");
  }
  KVP_TRY(check_count(m.executed, kMaxPlanNodes, "execution_status.executed"));
  for (size_t i = 0; i < m.executed.size(); ++i) {
    const auto& e = m.executed[i];
    const auto where = fmt::format("execution_status.executed[{}]", i);
    KVP_TRY(check_text(e.action, kMaxIdBytes, where + ".action"));
    KVP_TRY(check_names(e.arguments, kMaxArguments, where + ".arguments"));
    KVP_TRY(check_text(e.sensed, kMaxReasonBytes, where + ".sensed"));
    KVP_TRY(check_outcome(e.outcome, where + ".outcome"));
    KVP_TRY(check_text(e.robot_id, kMaxIdBytes, where + ".robot_id"));
    KVP_TRY(check_enum(e.role, kRoleMax, where + ".role"));
    KVP_TRY(check_enum(e.state, kNodeStateMax, where + ".state"));
  }
  KVP_TRY(check_enum(m.in_flight.role, kRoleMax, "execution_status.in_flight.role"));
  KVP_TRY(check_text(m.in_flight.action, kMaxIdBytes, "execution_status.in_flight.action"));
  KVP_TRY(
      check_names(m.in_flight.arguments, kMaxArguments, "execution_status.in_flight.arguments"));
  KVP_TRY(check_text(m.in_flight.sensed, kMaxReasonBytes, "execution_status.in_flight.sensed"));
  KVP_TRY(check_count(m.effects, kMaxDependencies, "execution_status.effects"));
  for (const auto& d : m.effects) {
    KVP_TRY(check_text(d.source_id, kMaxIdBytes, "execution_status.effects.source_id"));
  }
  return {};
}

Valid validate(const ServerPresence& m) {
  if (m.incarnation == 0) return bad("server_presence.incarnation", "must not be 0");
  KVP_TRY(check_enum(m.state, kServerStateMax, "server_presence.state"));
  if (m.epoch < 0) return bad("server_presence.epoch", "must be >= 0");
  return {};
}

Valid validate(const AgentStatus& m) {
  KVP_TRY(check_id(m.robot_id, "agent_status.robot_id"));
  KVP_TRY(check_enum(m.role, kRoleMax, "agent_status.role"));
  KVP_TRY(check_enum(m.state, kAgentStateMax, "agent_status.state"));
  KVP_TRY(check_enum(m.last_state, kStepStateMax, "agent_status.last_state"));
  KVP_TRY(check_names(m.actions, kMaxActions, "agent_status.actions"));
  if (!std::isfinite(m.heartbeat_period) || m.heartbeat_period < 0) {
    return bad("agent_status.heartbeat_period", "must be finite and >= 0");
  }
  return {};
}

Valid validate(const Cancel& m) {
  KVP_TRY(check_id(m.request_id, "cancel.request_id"));
  KVP_TRY(check_text(m.client_id, kMaxIdBytes, "cancel.client_id"));
  KVP_TRY(check_text(m.reason, kMaxReasonBytes, "cancel.reason"));
  return {};
}

}  // namespace kvp::msg
