#include "idl/msg/convert.h"

#include <type_traits>

namespace kvp::msg {
namespace {

// --- leaves
char* to_c_str(const std::string& s) { return dds_string_dup(s.c_str()); }
std::string from_c_str(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

template <class CSeq>
void alloc_seq(CSeq& out, size_t n) {
  using Elem = std::remove_pointer_t<decltype(out._buffer)>;
  out._maximum = out._length = static_cast<uint32_t>(n);
  out._release = true;
  out._buffer = n == 0 ? nullptr : static_cast<Elem*>(dds_alloc(sizeof(Elem) * n));
}

// Sequences of plain numbers.
template <class CSeq, class V>
void num_seq_to_c(const std::vector<V>& in, CSeq& out) {
  alloc_seq(out, in.size());
  for (size_t i = 0; i < in.size(); ++i) out._buffer[i] = in[i];
}
template <class V, class CSeq>
std::vector<V> num_seq_from_c(const CSeq& in) {
  return std::vector<V>(in._buffer, in._buffer + in._length);
}

void str_seq_to_c(const std::vector<std::string>& in, dds_sequence_string& out) {
  alloc_seq(out, in.size());
  for (size_t i = 0; i < in.size(); ++i) out._buffer[i] = to_c_str(in[i]);
}
std::vector<std::string> str_seq_from_c(const dds_sequence_string& in) {
  std::vector<std::string> out;
  out.reserve(in._length);
  for (uint32_t i = 0; i < in._length; ++i) out.push_back(from_c_str(in._buffer[i]));
  return out;
}

// Sequences of structs: element conversions are the overloads below.
template <class CSeq, class V>
void seq_to_c(const std::vector<V>& in, CSeq& out);
template <class V, class CSeq>
std::vector<V> seq_from_c(const CSeq& in);

Time from_c_time(const kvp_msgs_msg_dds__Time_& in) { return {in.sec, in.nanosec}; }
void to_c_time(const Time& in, kvp_msgs_msg_dds__Time_& out) {
  out.sec = in.sec;
  out.nanosec = in.nanosec;
}

void to_c_el(const Pose& in, kvp_msgs_msg_dds__Pose_& out) {
  out.position = {in.position.x, in.position.y, in.position.z};
  out.orientation = {in.orientation.x, in.orientation.y, in.orientation.z, in.orientation.w};
}
Pose from_c_el(const kvp_msgs_msg_dds__Pose_& in) {
  return {{in.position.x, in.position.y, in.position.z},
          {in.orientation.x, in.orientation.y, in.orientation.z, in.orientation.w}};
}
void to_c_el(const Pose2D& in, kvp_msgs_msg_dds__Pose2D_& out) { out = {in.x, in.y, in.theta}; }
Pose2D from_c_el(const kvp_msgs_msg_dds__Pose2D_& in) { return {in.x, in.y, in.theta}; }

void to_c_el(const KeyValue& in, kvp_msgs_msg_dds__KeyValue_& out) {
  out.key = to_c_str(in.key);
  out.value = to_c_str(in.value);
}
KeyValue from_c_el(const kvp_msgs_msg_dds__KeyValue_& in) {
  return {from_c_str(in.key), from_c_str(in.value)};
}

void to_c_el(const Outcome& in, kvp_msgs_msg_dds__Outcome_& out) {
  out.kind = static_cast<uint8_t>(in.kind);
  out.flag = in.flag;
  out.value = to_c_str(in.value);
}
Outcome from_c_el(const kvp_msgs_msg_dds__Outcome_& in) {
  return {static_cast<OutcomeKind>(in.kind), in.flag, from_c_str(in.value)};
}

void to_c_el(const WorldDependency& in, kvp_msgs_msg_dds__WorldDependency_& out) {
  out.source_id = to_c_str(in.source_id);
  out.sequence_number = in.sequence_number;
}
WorldDependency from_c_el(const kvp_msgs_msg_dds__WorldDependency_& in) {
  return {from_c_str(in.source_id), in.sequence_number};
}

void to_c_el(const JointTrajectoryPoint& in, kvp_msgs_msg_dds__JointTrajectoryPoint_& out) {
  out.time_from_start = in.time_from_start;
  num_seq_to_c(in.positions, out.positions);
  num_seq_to_c(in.velocities, out.velocities);
}
JointTrajectoryPoint from_c_el(const kvp_msgs_msg_dds__JointTrajectoryPoint_& in) {
  return {in.time_from_start, num_seq_from_c<double>(in.positions),
          num_seq_from_c<double>(in.velocities)};
}
void to_c_el(const BaseTrajectoryPoint& in, kvp_msgs_msg_dds__BaseTrajectoryPoint_& out) {
  out.time_from_start = in.time_from_start;
  to_c_el(in.pose, out.pose);
}
BaseTrajectoryPoint from_c_el(const kvp_msgs_msg_dds__BaseTrajectoryPoint_& in) {
  return {in.time_from_start, from_c_el(in.pose)};
}
void to_c_el(const Motion& in, kvp_msgs_msg_dds__Motion_& out) {
  str_seq_to_c(in.joints.joint_names, out.joints.joint_names);
  seq_to_c(in.joints.points, out.joints.points);
  seq_to_c(in.base, out.base);
}
Motion from_c_el(const kvp_msgs_msg_dds__Motion_& in) {
  Motion m;
  m.joints.joint_names = str_seq_from_c(in.joints.joint_names);
  m.joints.points = seq_from_c<JointTrajectoryPoint>(in.joints.points);
  m.base = seq_from_c<BaseTrajectoryPoint>(in.base);
  return m;
}

void to_c_el(const ObjectState& in, kvp_msgs_msg_dds__ObjectState_& out) {
  out.id = to_c_str(in.id);
  out.type = to_c_str(in.type);
  to_c_el(in.pose, out.pose);
  out.shape = to_c_str(in.shape);
  seq_to_c(in.attributes, out.attributes);
}
ObjectState from_c_el(const kvp_msgs_msg_dds__ObjectState_& in) {
  return {from_c_str(in.id), from_c_str(in.type), from_c_el(in.pose), from_c_str(in.shape),
          seq_from_c<KeyValue>(in.attributes)};
}
void to_c_el(const RobotState& in, kvp_msgs_msg_dds__RobotState_& out) {
  out.id = to_c_str(in.id);
  to_c_el(in.base_pose, out.base_pose);
  str_seq_to_c(in.joint_names, out.joint_names);
  num_seq_to_c(in.joint_positions, out.joint_positions);
}
RobotState from_c_el(const kvp_msgs_msg_dds__RobotState_& in) {
  return {from_c_str(in.id), from_c_el(in.base_pose), str_seq_from_c(in.joint_names),
          num_seq_from_c<double>(in.joint_positions)};
}
void to_c_el(const NamedLocation& in, kvp_msgs_msg_dds__NamedLocation_& out) {
  out.name = to_c_str(in.name);
  to_c_el(in.pose, out.pose);
}
NamedLocation from_c_el(const kvp_msgs_msg_dds__NamedLocation_& in) {
  return {from_c_str(in.name), from_c_el(in.pose)};
}

void to_c_el(const PlanEdge& in, kvp_msgs_msg_dds__PlanEdge_& out) {
  to_c_el(in.outcome, out.outcome);
  out.child = in.child;
}
PlanEdge from_c_el(const kvp_msgs_msg_dds__PlanEdge_& in) {
  return {from_c_el(in.outcome), in.child};
}
void to_c_el(const PlanNode& in, kvp_msgs_msg_dds__PlanNode_& out) {
  out.step_id = in.step_id;
  out.kind = static_cast<uint8_t>(in.kind);
  out.action = to_c_str(in.action);
  str_seq_to_c(in.arguments, out.arguments);
  out.robot_id = to_c_str(in.robot_id);
  out.role = static_cast<uint8_t>(in.role);
  to_c_el(in.motion, out.motion);
  seq_to_c(in.edges, out.edges);
  out.sensed = to_c_str(in.sensed);
}
PlanNode from_c_el(const kvp_msgs_msg_dds__PlanNode_& in) {
  PlanNode n;
  n.step_id = in.step_id;
  n.kind = static_cast<NodeKind>(in.kind);
  n.action = from_c_str(in.action);
  n.arguments = str_seq_from_c(in.arguments);
  n.robot_id = from_c_str(in.robot_id);
  n.role = static_cast<Role>(in.role);
  n.motion = from_c_el(in.motion);
  n.edges = seq_from_c<PlanEdge>(in.edges);
  n.sensed = from_c_str(in.sensed);
  return n;
}

void to_c_el(const NodeStatus& in, kvp_msgs_msg_dds__NodeState_& out) {
  out.step_id = in.step_id;
  out.state = static_cast<uint8_t>(in.state);
}
NodeStatus from_c_el(const kvp_msgs_msg_dds__NodeState_& in) {
  return {in.step_id, static_cast<NodeState>(in.state)};
}
void to_c_el(const BranchTaken& in, kvp_msgs_msg_dds__BranchTaken_& out) {
  out.step_id = in.step_id;
  to_c_el(in.outcome, out.outcome);
  out.revision = in.revision;
}
BranchTaken from_c_el(const kvp_msgs_msg_dds__BranchTaken_& in) {
  return {in.step_id, from_c_el(in.outcome), in.revision};
}
void to_c_el(const ExecutedStep& in, kvp_msgs_msg_dds__ExecutedStep_& out) {
  out.revision = in.revision;
  out.step_id = in.step_id;
  out.action = to_c_str(in.action);
  str_seq_to_c(in.arguments, out.arguments);
  out.robot_id = to_c_str(in.robot_id);
  out.role = static_cast<uint8_t>(in.role);
  to_c_time(in.start, out.start);
  to_c_time(in.end, out.end);
  out.state = static_cast<uint8_t>(in.state);
  to_c_el(in.outcome, out.outcome);
  out.sensed = to_c_str(in.sensed);
}
ExecutedStep from_c_el(const kvp_msgs_msg_dds__ExecutedStep_& in) {
  ExecutedStep e;
  e.revision = in.revision;
  e.step_id = in.step_id;
  e.action = from_c_str(in.action);
  e.arguments = str_seq_from_c(in.arguments);
  e.robot_id = from_c_str(in.robot_id);
  e.role = static_cast<Role>(in.role);
  e.start = from_c_time(in.start);
  e.end = from_c_time(in.end);
  e.state = static_cast<NodeState>(in.state);
  e.outcome = from_c_el(in.outcome);
  e.sensed = from_c_str(in.sensed);
  return e;
}
void to_c_el(const WorldOverride& in, kvp_msgs_msg_dds__WorldOverride_& out) {
  out.fact = to_c_str(in.fact);
  out.problem_value = to_c_str(in.problem_value);
  out.world_value = to_c_str(in.world_value);
}
WorldOverride from_c_el(const kvp_msgs_msg_dds__WorldOverride_& in) {
  return {from_c_str(in.fact), from_c_str(in.problem_value), from_c_str(in.world_value)};
}

template <class CSeq, class V>
void seq_to_c(const std::vector<V>& in, CSeq& out) {
  alloc_seq(out, in.size());
  for (size_t i = 0; i < in.size(); ++i) to_c_el(in[i], out._buffer[i]);
}
template <class V, class CSeq>
std::vector<V> seq_from_c(const CSeq& in) {
  std::vector<V> out;
  out.reserve(in._length);
  for (uint32_t i = 0; i < in._length; ++i) out.push_back(from_c_el(in._buffer[i]));
  return out;
}

}  // namespace

// --- topic types

void to_c(const WorldState& in, kvp_msgs_msg_dds__WorldState_& out) {
  out.source_id = to_c_str(in.source_id);
  out.sequence_number = in.sequence_number;
  to_c_time(in.stamp, out.stamp);
  seq_to_c(in.objects, out.objects);
  seq_to_c(in.robots, out.robots);
  seq_to_c(in.locations, out.locations);
  seq_to_c(in.includes, out.includes);
}
WorldState from_c(const kvp_msgs_msg_dds__WorldState_& in) {
  return {from_c_str(in.source_id),
          in.sequence_number,
          from_c_time(in.stamp),
          seq_from_c<ObjectState>(in.objects),
          seq_from_c<RobotState>(in.robots),
          seq_from_c<NamedLocation>(in.locations),
          seq_from_c<WorldDependency>(in.includes)};
}

void to_c(const PlanRequest& in, kvp_msgs_msg_dds__PlanRequest_& out) {
  out.request_id = to_c_str(in.request_id);
  out.client_id = to_c_str(in.client_id);
  out.slot = in.slot;
  str_seq_to_c(in.robot_ids, out.robot_ids);
  out.domain = to_c_str(in.domain);
  out.problem = to_c_str(in.problem);
  out.goal = to_c_str(in.goal);
  out.options.time_limit = in.options.time_limit;
  out.options.mode = static_cast<uint8_t>(in.options.mode);
  out.options.max_replans = in.options.max_replans;
  out.options.ignore_world = in.options.ignore_world;
  to_c_time(in.stamp, out.stamp);
}
PlanRequest from_c(const kvp_msgs_msg_dds__PlanRequest_& in) {
  PlanRequest r;
  r.request_id = from_c_str(in.request_id);
  r.client_id = from_c_str(in.client_id);
  r.slot = in.slot;
  r.robot_ids = str_seq_from_c(in.robot_ids);
  r.domain = from_c_str(in.domain);
  r.problem = from_c_str(in.problem);
  r.goal = from_c_str(in.goal);
  r.options = {in.options.time_limit, static_cast<Mode>(in.options.mode), in.options.max_replans,
               in.options.ignore_world};
  r.stamp = from_c_time(in.stamp);
  return r;
}

void to_c(const Plan& in, kvp_msgs_msg_dds__Plan_& out) {
  out.slot = in.slot;
  out.request_id = to_c_str(in.request_id);
  out.client_id = to_c_str(in.client_id);
  out.revision = in.revision;
  out.status = static_cast<uint8_t>(in.status);
  out.reason = to_c_str(in.reason);
  out.planning_time = in.planning_time;
  seq_to_c(in.nodes, out.nodes);
  to_c_time(in.stamp, out.stamp);
  seq_to_c(in.world_overrides, out.world_overrides);
}
Plan from_c(const kvp_msgs_msg_dds__Plan_& in) {
  Plan p;
  p.slot = in.slot;
  p.request_id = from_c_str(in.request_id);
  p.client_id = from_c_str(in.client_id);
  p.revision = in.revision;
  p.status = static_cast<PlanStatus>(in.status);
  p.reason = from_c_str(in.reason);
  p.planning_time = in.planning_time;
  p.nodes = seq_from_c<PlanNode>(in.nodes);
  p.stamp = from_c_time(in.stamp);
  p.world_overrides = seq_from_c<WorldOverride>(in.world_overrides);
  return p;
}

void to_c(const StepCommand& in, kvp_msgs_msg_dds__StepCommand_& out) {
  out.robot_id = to_c_str(in.robot_id);
  out.role = static_cast<uint8_t>(in.role);
  out.incarnation = in.incarnation;
  out.command_id = in.command_id;
  out.agent_incarnation = in.agent_incarnation;
  out.kind = static_cast<uint8_t>(in.kind);
  out.request_id = to_c_str(in.request_id);
  out.revision = in.revision;
  out.step_id = in.step_id;
  out.action = to_c_str(in.action);
  str_seq_to_c(in.arguments, out.arguments);
  to_c_el(in.motion, out.motion);
  seq_to_c(in.depends_on, out.depends_on);
  to_c_time(in.stamp, out.stamp);
}
StepCommand from_c(const kvp_msgs_msg_dds__StepCommand_& in) {
  StepCommand c;
  c.robot_id = from_c_str(in.robot_id);
  c.role = static_cast<Role>(in.role);
  c.incarnation = in.incarnation;
  c.command_id = in.command_id;
  c.agent_incarnation = in.agent_incarnation;
  c.kind = static_cast<CommandKind>(in.kind);
  c.request_id = from_c_str(in.request_id);
  c.revision = in.revision;
  c.step_id = in.step_id;
  c.action = from_c_str(in.action);
  c.arguments = str_seq_from_c(in.arguments);
  c.motion = from_c_el(in.motion);
  c.depends_on = seq_from_c<WorldDependency>(in.depends_on);
  c.stamp = from_c_time(in.stamp);
  return c;
}

void to_c(const StepResult& in, kvp_msgs_msg_dds__StepResult_& out) {
  out.robot_id = to_c_str(in.robot_id);
  out.role = static_cast<uint8_t>(in.role);
  out.incarnation = in.incarnation;
  out.command_id = in.command_id;
  out.agent_incarnation = in.agent_incarnation;
  out.request_id = to_c_str(in.request_id);
  out.step_id = in.step_id;
  out.state = static_cast<uint8_t>(in.state);
  out.progress = in.progress;
  to_c_el(in.outcome, out.outcome);
  out.reason = to_c_str(in.reason);
  to_c_el(in.effect, out.effect);
  to_c_time(in.stamp, out.stamp);
}
StepResult from_c(const kvp_msgs_msg_dds__StepResult_& in) {
  StepResult r;
  r.robot_id = from_c_str(in.robot_id);
  r.role = static_cast<Role>(in.role);
  r.incarnation = in.incarnation;
  r.command_id = in.command_id;
  r.agent_incarnation = in.agent_incarnation;
  r.request_id = from_c_str(in.request_id);
  r.step_id = in.step_id;
  r.state = static_cast<StepState>(in.state);
  r.progress = in.progress;
  r.outcome = from_c_el(in.outcome);
  r.reason = from_c_str(in.reason);
  r.effect = from_c_el(in.effect);
  r.stamp = from_c_time(in.stamp);
  return r;
}

void to_c(const ExecutionStatus& in, kvp_msgs_msg_dds__ExecutionStatus_& out) {
  out.slot = in.slot;
  out.request_id = to_c_str(in.request_id);
  out.client_id = to_c_str(in.client_id);
  out.revision = in.revision;
  out.state = static_cast<uint8_t>(in.state);
  out.reason = to_c_str(in.reason);
  num_seq_to_c(in.active_steps, out.active_steps);
  seq_to_c(in.nodes, out.nodes);
  seq_to_c(in.branches, out.branches);
  out.progress = in.progress;
  to_c_time(in.stamp, out.stamp);
  out.server_incarnation = in.server_incarnation;
  seq_to_c(in.executed, out.executed);
  out.in_flight.incarnation = in.in_flight.incarnation;
  out.in_flight.command_id = in.in_flight.command_id;
  out.in_flight.agent_incarnation = in.in_flight.agent_incarnation;
  out.in_flight.step_id = in.in_flight.step_id;
  out.in_flight.role = static_cast<uint8_t>(in.in_flight.role);
  out.in_flight.action = to_c_str(in.in_flight.action);
  str_seq_to_c(in.in_flight.arguments, out.in_flight.arguments);
  out.in_flight.sensed = to_c_str(in.in_flight.sensed);
  to_c_time(in.in_flight.started, out.in_flight.started);
  seq_to_c(in.effects, out.effects);
  out.replans_left = in.replans_left;
  out.robot_id = to_c_str(in.robot_id);
  out.queue_position = in.queue_position;
}
ExecutionStatus from_c(const kvp_msgs_msg_dds__ExecutionStatus_& in) {
  ExecutionStatus s;
  s.slot = in.slot;
  s.request_id = from_c_str(in.request_id);
  s.client_id = from_c_str(in.client_id);
  s.revision = in.revision;
  s.state = static_cast<RequestState>(in.state);
  s.reason = from_c_str(in.reason);
  s.active_steps = num_seq_from_c<uint32_t>(in.active_steps);
  s.nodes = seq_from_c<NodeStatus>(in.nodes);
  s.branches = seq_from_c<BranchTaken>(in.branches);
  s.progress = in.progress;
  s.stamp = from_c_time(in.stamp);
  s.server_incarnation = in.server_incarnation;
  s.executed = seq_from_c<ExecutedStep>(in.executed);
  s.in_flight.incarnation = in.in_flight.incarnation;
  s.in_flight.command_id = in.in_flight.command_id;
  s.in_flight.agent_incarnation = in.in_flight.agent_incarnation;
  s.in_flight.step_id = in.in_flight.step_id;
  s.in_flight.role = static_cast<Role>(in.in_flight.role);
  s.in_flight.action = from_c_str(in.in_flight.action);
  s.in_flight.arguments = str_seq_from_c(in.in_flight.arguments);
  s.in_flight.sensed = from_c_str(in.in_flight.sensed);
  s.in_flight.started = from_c_time(in.in_flight.started);
  s.effects = seq_from_c<WorldDependency>(in.effects);
  s.replans_left = in.replans_left;
  s.robot_id = from_c_str(in.robot_id);
  s.queue_position = in.queue_position;
  return s;
}

void to_c(const AgentStatus& in, kvp_msgs_msg_dds__AgentStatus_& out) {
  out.robot_id = to_c_str(in.robot_id);
  out.role = static_cast<uint8_t>(in.role);
  out.state = static_cast<uint8_t>(in.state);
  out.agent_incarnation = in.agent_incarnation;
  out.current_incarnation = in.current_incarnation;
  out.current_command_id = in.current_command_id;
  out.last_incarnation = in.last_incarnation;
  out.last_command_id = in.last_command_id;
  out.last_state = static_cast<uint8_t>(in.last_state);
  out.progress = in.progress;
  str_seq_to_c(in.actions, out.actions);
  out.heartbeat_period = in.heartbeat_period;
  to_c_time(in.stamp, out.stamp);
}
AgentStatus from_c(const kvp_msgs_msg_dds__AgentStatus_& in) {
  AgentStatus a;
  a.robot_id = from_c_str(in.robot_id);
  a.role = static_cast<Role>(in.role);
  a.state = static_cast<AgentState>(in.state);
  a.agent_incarnation = in.agent_incarnation;
  a.current_incarnation = in.current_incarnation;
  a.current_command_id = in.current_command_id;
  a.last_incarnation = in.last_incarnation;
  a.last_command_id = in.last_command_id;
  a.last_state = static_cast<StepState>(in.last_state);
  a.progress = in.progress;
  a.actions = str_seq_from_c(in.actions);
  a.heartbeat_period = in.heartbeat_period;
  a.stamp = from_c_time(in.stamp);
  return a;
}

void to_c(const Cancel& in, kvp_msgs_msg_dds__Cancel_& out) {
  out.request_id = to_c_str(in.request_id);
  out.client_id = to_c_str(in.client_id);
  out.reason = to_c_str(in.reason);
  to_c_time(in.stamp, out.stamp);
}
Cancel from_c(const kvp_msgs_msg_dds__Cancel_& in) {
  return {from_c_str(in.request_id), from_c_str(in.client_id), from_c_str(in.reason),
          from_c_time(in.stamp)};
}

void to_c(const ServerPresence& in, kvp_msgs_msg_dds__ServerPresence_& out) {
  out.incarnation = in.incarnation;
  out.state = static_cast<uint8_t>(in.state);
  out.epoch = in.epoch;
  out.priority = in.priority;
  to_c_time(in.started, out.started);
  to_c_time(in.stamp, out.stamp);
}
ServerPresence from_c(const kvp_msgs_msg_dds__ServerPresence_& in) {
  return {in.incarnation,
          static_cast<ServerState>(in.state),
          in.epoch,
          in.priority,
          from_c_time(in.started),
          from_c_time(in.stamp)};
}

}  // namespace kvp::msg
