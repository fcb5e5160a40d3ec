#pragma once
// Receiving-side validation of every topic type: a reader drops (and logs) a sample that fails,
// so no layer above ever sees an out-of-range enum, an empty key, a NaN or a non-unit
// quaternion. The reason names the field, e.g. "plan.nodes[3].role: 9 is out of range".

#include <cstddef>
#include <expected>
#include <string>

#include "idl/msg/types.h"

namespace kvp::msg {

/// Upper bound of the size of text fields that carry domain or problem text (bytes).
inline constexpr size_t kMaxTextBytes = 1 << 20;

using Valid = std::expected<void, std::string>;

Valid validate(const WorldState& m);
Valid validate(const PlanRequest& m);
Valid validate(const Plan& m);
Valid validate(const StepCommand& m);
Valid validate(const StepResult& m);
Valid validate(const ExecutionStatus& m);
Valid validate(const AgentStatus& m);
Valid validate(const Cancel& m);

}  // namespace kvp::msg
