#pragma once
// C++ value types of KVP's topics, one per IDL struct in idl/kvp_msgs/, with the same field
// names. Code above idl/ uses these; idl/msg/convert.h maps them to the generated C types.
// Units SI, angles in radians; poses in the world frame unless a field says otherwise.

#include <cstdint>
#include <string>
#include <vector>

namespace kvp::msg {

struct Time {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  bool operator==(const Time&) const = default;
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vector3&) const = default;
};
/// Unit quaternion (x, y, z, w); identity by default.
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
  bool operator==(const Quaternion&) const = default;
};
struct Pose {
  Vector3 position;
  Quaternion orientation;
  bool operator==(const Pose&) const = default;
};
/// Planar pose: metres, theta in radians about +z.
struct Pose2D {
  double x = 0, y = 0, theta = 0;
  bool operator==(const Pose2D&) const = default;
};
struct KeyValue {
  std::string key, value;
  bool operator==(const KeyValue&) const = default;
};

enum class Role : uint8_t { kNone = 0, kBase = 1, kArm = 2, kForceSensor = 3 };
inline constexpr uint8_t kRoleMax = 3;

enum class OutcomeKind : uint8_t { kNone = 0, kBool = 1, kValue = 2 };
inline constexpr uint8_t kOutcomeKindMax = 2;
/// A sensing outcome: a boolean (`flag`) or a constant's name (`value`).
struct Outcome {
  OutcomeKind kind = OutcomeKind::kNone;
  bool flag = false;
  std::string value;
  bool operator==(const Outcome&) const = default;
};

struct JointTrajectoryPoint {
  double time_from_start = 0;  // seconds
  std::vector<double> positions;
  std::vector<double> velocities;
  bool operator==(const JointTrajectoryPoint&) const = default;
};
struct JointTrajectory {
  std::vector<std::string> joint_names;
  std::vector<JointTrajectoryPoint> points;
  bool operator==(const JointTrajectory&) const = default;
};
struct BaseTrajectoryPoint {
  double time_from_start = 0;  // seconds
  Pose2D pose;
  bool operator==(const BaseTrajectoryPoint&) const = default;
};
struct Motion {
  JointTrajectory joints;
  std::vector<BaseTrajectoryPoint> base;
  bool operator==(const Motion&) const = default;
};

/// A sample of a world-state source (WorldDependency_ in common.idl).
struct WorldDependency {
  std::string source_id;
  uint64_t sequence_number = 0;
  bool operator==(const WorldDependency&) const = default;
};

// --- rt/kvp/world_state
/// The ObjectState attribute naming the robot that holds the object ("" or absent: nobody). A
/// held object's pose moves with the robot; the server reads no location fact from it.
inline constexpr const char* kHeldByAttribute = "held_by";
struct ObjectState {
  std::string id, type;
  Pose pose;
  std::string shape;
  std::vector<KeyValue> attributes;
  bool operator==(const ObjectState&) const = default;
};
struct RobotState {
  std::string id;
  Pose2D base_pose;
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
  bool operator==(const RobotState&) const = default;
};
struct NamedLocation {
  std::string name;
  Pose pose;
  bool operator==(const NamedLocation&) const = default;
};
struct WorldState {
  std::string source_id;  // key
  uint64_t sequence_number = 0;
  Time stamp;
  std::vector<ObjectState> objects;
  std::vector<RobotState> robots;
  std::vector<NamedLocation> locations;
  std::vector<WorldDependency> includes;  ///< other sources' reports this state reflects
  bool operator==(const WorldState&) const = default;
};

// --- rt/kvp/plan_request
enum class Mode : uint8_t { kPlanOnly = 0, kPlanAndExecute = 1 };
inline constexpr uint8_t kModeMax = 1;
struct PlanOptions {
  double time_limit = 0;  // seconds; 0: server default
  Mode mode = Mode::kPlanOnly;
  uint32_t max_replans = 0;
  bool ignore_world = false;  ///< plan from the problem alone (no world-state overrides)
  bool operator==(const PlanOptions&) const = default;
};
struct PlanRequest {
  std::string request_id;
  std::string client_id;  // key, with slot
  uint32_t slot = 0;      // key: the client's slot for the request (PlanRequest.idl)
  std::vector<std::string> robot_ids;
  std::string domain, problem, goal;
  PlanOptions options;
  Time stamp;
  bool operator==(const PlanRequest&) const = default;
};

// --- rt/kvp/plan
enum class PlanStatus : uint8_t {
  kPending = 0,
  kSolved = 1,
  kUnsolvable = 2,
  kLimit = 3,
  kInvalid = 4,
  kCanceled = 5
};
inline constexpr uint8_t kPlanStatusMax = 5;
enum class NodeKind : uint8_t { kAction = 0, kGoal = 1, kBranch = 2 };
inline constexpr uint8_t kNodeKindMax = 2;
struct PlanEdge {
  Outcome outcome;
  uint32_t child = 0;
  bool operator==(const PlanEdge&) const = default;
};
struct PlanNode {
  uint32_t step_id = 0;
  NodeKind kind = NodeKind::kAction;
  std::string action;
  std::vector<std::string> arguments;
  std::string robot_id;
  Role role = Role::kNone;
  Motion motion;
  std::vector<PlanEdge> edges;
  std::string sensed;  ///< what a sensing step senses / what a branch node decides on
  bool operator==(const PlanNode&) const = default;
};
/// A fact the world state replaced (WorldOverride_ in Plan.idl).
struct WorldOverride {
  std::string fact, problem_value, world_value;
  bool operator==(const WorldOverride&) const = default;
};
struct Plan {
  uint32_t slot = 0;  // key: the server's slot for the request (idl/README.md, "Keys")
  std::string request_id;
  std::string client_id;
  uint32_t revision = 0;
  PlanStatus status = PlanStatus::kPending;
  std::string reason;
  double planning_time = 0;     // seconds
  std::vector<PlanNode> nodes;  // nodes[0] is the root
  Time stamp;
  std::vector<WorldOverride> world_overrides;
  bool operator==(const Plan&) const = default;
};

// --- rt/kvp/step_command, rt/kvp/step_result
enum class CommandKind : uint8_t { kExecute = 0, kStop = 1, kQuery = 2 };
inline constexpr uint8_t kCommandKindMax = 2;
struct StepCommand {
  std::string robot_id;      // key
  Role role = Role::kNone;   // key
  uint64_t incarnation = 0;  ///< the issuing server run; with command_id names the command
  uint64_t command_id = 0;
  uint64_t agent_incarnation = 0;  ///< the agent run addressed; 0: any
  CommandKind kind = CommandKind::kExecute;
  std::string request_id;
  uint32_t revision = 0;
  uint32_t step_id = 0;
  std::string action;
  std::vector<std::string> arguments;
  Motion motion;
  std::vector<WorldDependency> depends_on;  ///< effects of earlier steps this one needs seen
  Time stamp;
  bool operator==(const StepCommand&) const = default;
};
enum class StepState : uint8_t {
  kAccepted = 0,
  kRunning = 1,
  kSucceeded = 2,
  kFailed = 3,
  kCanceled = 4,
  kRejected = 5
};
inline constexpr uint8_t kStepStateMax = 5;
struct StepResult {
  std::string robot_id;      // key
  Role role = Role::kNone;   // key
  uint64_t incarnation = 0;  // of the command this answers
  uint64_t command_id = 0;   // the command this answers (not a key: see Step.idl)
  uint64_t agent_incarnation = 0;
  std::string request_id;
  uint32_t step_id = 0;
  StepState state = StepState::kAccepted;
  float progress = 0;
  Outcome outcome;
  std::string reason;
  WorldDependency effect;  ///< where a succeeded step's effect shows; empty source: none
  Time stamp;
  bool operator==(const StepResult&) const = default;
};

// --- rt/kvp/execution_status
enum class RequestState : uint8_t {
  kAccepted = 0,
  kPlanning = 1,
  kExecuting = 2,
  kCanceling = 3,
  kSucceeded = 4,
  kFailed = 5,
  kCanceled = 6,
  kAborted = 7
};
inline constexpr uint8_t kRequestStateMax = 7;
inline bool is_terminal(RequestState s) { return static_cast<uint8_t>(s) >= 4; }
enum class NodeState : uint8_t { kPending = 0, kActive = 1, kDone = 2, kFailed = 3, kSkipped = 4 };
inline constexpr uint8_t kNodeStateMax = 4;
struct NodeStatus {
  uint32_t step_id = 0;
  NodeState state = NodeState::kPending;
  bool operator==(const NodeStatus&) const = default;
};
struct BranchTaken {
  uint32_t step_id = 0;  ///< of `revision`
  Outcome outcome;
  uint32_t revision =
      0;  ///< the plan revision step_id belongs to (0: an older server's, the status's)
  bool operator==(const BranchTaken&) const = default;
};
/// A step sent to an agent, as it ran (ExecutedStep_ in ExecutionStatus.idl).
struct ExecutedStep {
  uint32_t revision = 0;
  uint32_t step_id = 0;
  std::string action;
  std::vector<std::string> arguments;  ///< as sent: run-time values filled in
  std::string robot_id;
  Role role = Role::kNone;
  Time start;  ///< wall clock, UTC
  Time end;    ///< zero while the step runs
  NodeState state = NodeState::kActive;
  Outcome outcome;
  std::string sensed;  ///< what a sensing step senses; empty: not a sensing step
  bool operator==(const ExecutedStep&) const = default;
};
/// The command of the step being executed (InFlight_); command_id 0: none.
struct InFlight {
  uint64_t incarnation = 0;
  uint64_t command_id = 0;
  uint64_t agent_incarnation = 0;
  uint32_t step_id = 0;
  Role role = Role::kNone;
  std::string action;
  std::vector<std::string> arguments;
  std::string sensed;
  Time started;
  bool operator==(const InFlight&) const = default;
};
struct ExecutionStatus {
  uint32_t slot = 0;  // key: the server's slot for the request, the same as its Plan's
  std::string request_id;
  std::string client_id;
  uint32_t revision = 0;
  RequestState state = RequestState::kAccepted;
  std::string reason;
  std::vector<uint32_t> active_steps;
  std::vector<NodeStatus> nodes;
  std::vector<BranchTaken> branches;
  float progress = 0;
  Time stamp;
  // Resumable state (idl/README.md, "Standby servers").
  uint64_t server_incarnation = 0;
  std::vector<ExecutedStep> executed;  ///< every revision's steps sent so far, in start order
  InFlight in_flight;
  std::vector<WorldDependency> effects;
  uint32_t replans_left = 0;
  // Fleet dispatch: the robot executing the request or the one it waits for ("" before one is
  // chosen); 0 = executing (or no robot yet), n >= 1 = n requests served on it before this one.
  std::string robot_id;
  uint32_t queue_position = 0;
  bool operator==(const ExecutionStatus&) const = default;
};

// --- rt/kvp/agent_status
enum class AgentState : uint8_t { kIdle = 0, kBusy = 1, kError = 2, kShutdown = 3 };
inline constexpr uint8_t kAgentStateMax = 3;
struct AgentStatus {
  std::string robot_id;     // key
  Role role = Role::kNone;  // key
  AgentState state = AgentState::kIdle;
  uint64_t agent_incarnation = 0;
  uint64_t current_incarnation = 0;
  uint64_t current_command_id = 0;
  uint64_t last_incarnation = 0;  ///< the last command the agent ended, by incarnation and id
  uint64_t last_command_id = 0;
  StepState last_state = StepState::kAccepted;
  float progress = 0;
  std::vector<std::string> actions;
  double heartbeat_period = 0;  // seconds
  Time stamp;
  bool operator==(const AgentStatus&) const = default;
};

// --- rt/kvp/cancel
// --- rt/kvp/server_presence
enum class ServerState : uint8_t { kStarting = 0, kStandby = 1, kActive = 2 };
inline constexpr uint8_t kServerStateMax = 2;
struct ServerPresence {
  uint64_t incarnation = 0;  // key
  ServerState state = ServerState::kStarting;
  int32_t epoch = 0;
  int32_t priority = 0;
  Time started;
  Time stamp;
  bool operator==(const ServerPresence&) const = default;
};

struct Cancel {
  std::string request_id;  // key
  std::string client_id;
  std::string reason;
  Time stamp;
  bool operator==(const Cancel&) const = default;
};

}  // namespace kvp::msg
