#pragma once
// Readable names of the wire enumerations (lower case, as the CLI prints them and JSON holds
// them), and their inverses for reading JSON back.

#include <optional>
#include <string>
#include <string_view>

#include "idl/msg/types.h"

namespace kvp::msg {

std::string_view to_string(RequestState s);  // "accepted", ..., "succeeded", "failed"
std::string_view to_string(PlanStatus s);    // "pending", "solved", "unsolvable", ...
std::string_view to_string(NodeState s);     // "pending", "active", "done", ...
std::string_view to_string(NodeKind k);      // "action", "goal", "branch"
std::string_view to_string(Role r);          // "none", "base", "arm", "force_sensor"
std::string_view to_string(OutcomeKind k);   // "none", "bool", "value"

std::optional<PlanStatus> plan_status_from_string(std::string_view s);
std::optional<NodeKind> node_kind_from_string(std::string_view s);
std::optional<Role> role_from_string(std::string_view s);
std::optional<OutcomeKind> outcome_kind_from_string(std::string_view s);

/// The label of an edge's outcome: "true"/"false", the constant, or "" for OUTCOME_NONE.
std::string outcome_label(const Outcome& o);

}  // namespace kvp::msg
