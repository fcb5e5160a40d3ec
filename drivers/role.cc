#include "drivers/role.h"

namespace kvp::drivers {

std::string_view role_name(msg::Role role) {
  switch (role) {
    case msg::Role::kBase:
      return "base";
    case msg::Role::kArm:
      return "arm";
    case msg::Role::kForceSensor:
      return "force";
    case msg::Role::kNone:
      break;
  }
  return "none";
}

std::optional<msg::Role> parse_role(std::string_view name) {
  if (name == "base") return msg::Role::kBase;
  if (name == "arm") return msg::Role::kArm;
  if (name == "force" || name == "force_sensor") return msg::Role::kForceSensor;
  return std::nullopt;
}

}  // namespace kvp::drivers
