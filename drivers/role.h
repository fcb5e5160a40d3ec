#pragma once
// Role names as used on command lines and in scenario files.

#include <optional>
#include <string_view>

#include "idl/msg/types.h"

namespace kvp::drivers {

/// The short name of a role: "base", "arm", "force"; "none" otherwise.
std::string_view role_name(msg::Role role);
/// The role of "base", "arm", "force" or "force_sensor"; nullopt for anything else.
std::optional<msg::Role> parse_role(std::string_view name);

}  // namespace kvp::drivers
