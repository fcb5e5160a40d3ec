#include "knowledge/pddl/error.h"

#include <fmt/core.h>

namespace kvp::pddl {

std::string Error::to_string(std::string_view severity) const {
  if (where.line <= 0) return fmt::format("{}: {}: {}", file, severity, message);
  return fmt::format("{}:{}:{}: {}: {}", file, where.line, where.column, severity, message);
}

Error make_error(const std::string& file, Location where, std::string message) {
  return Error{file, where, std::move(message)};
}

}  // namespace kvp::pddl
