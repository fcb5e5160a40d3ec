#pragma once
// Receiving-side validation of every topic type: a reader drops (and logs) a sample that fails,
// so no layer above ever sees an out-of-range enum, an empty key, a NaN or a non-unit
// quaternion. The reason names the field, e.g. "plan.nodes[3].role: 9 is out of range".

#include <cstddef>
#include <expected>
#include <string>
#include <string_view>

#include "idl/msg/types.h"

namespace kvp::msg {

/// The wire's limits, enforced on receipt (idl/README.md, "Limits"). A sample over a limit is
/// dropped with a reason naming the field; a plan request over one is answered FAILED.
inline constexpr size_t kMaxTextBytes = 1 << 20;  ///< problem and goal text (bytes)
inline constexpr size_t kMaxIdBytes = 256;        ///< ids, names, actions, arguments (bytes)
inline constexpr size_t kMaxReasonBytes = 4096;   ///< reasons and attribute values (bytes)
inline constexpr size_t kMaxArguments = 64;       ///< arguments of one step
inline constexpr size_t kMaxRobotIds = 64;        ///< robots named by one request
inline constexpr size_t kMaxActions = 256;        ///< actions an agent announces
inline constexpr size_t kMaxDependencies = 64;    ///< depends_on of a command
inline constexpr size_t kMaxIncludes = 4096;      ///< includes of a world state
inline constexpr size_t kMaxJoints = 64;          ///< joints of a trajectory or robot
inline constexpr size_t kMaxTrajectoryPoints = 100000;
inline constexpr size_t kMaxPlanNodes = 1000000;    ///< nodes of a plan (and of a status)
inline constexpr size_t kMaxEdges = 4096;           ///< edges of one plan node
inline constexpr size_t kMaxWorldObjects = 100000;  ///< objects, robots or locations
inline constexpr size_t kMaxAttributes = 256;       ///< attributes of one object

/// At most `max_bytes` of `text`, cut at a character boundary, with "..." and the full size
/// when cut: what a reason quotes of an offending input.
std::string excerpt(std::string_view text, size_t max_bytes = 64);
/// `text` cut to fit `max_bytes` (at a character boundary, ending "... (N bytes)" when cut):
/// what a writer does to a reason before it goes on the wire or into a log.
std::string bounded(std::string text, size_t max_bytes = kMaxReasonBytes);

using Valid = std::expected<void, std::string>;

Valid validate(const WorldState& m);
Valid validate(const PlanRequest& m);
Valid validate(const Plan& m);
Valid validate(const StepCommand& m);
Valid validate(const StepResult& m);
Valid validate(const ExecutionStatus& m);
Valid validate(const AgentStatus& m);
Valid validate(const Cancel& m);
Valid validate(const ServerPresence& m);

}  // namespace kvp::msg
