#include "knowledge/error.h"

#include <fmt/format.h>

namespace kvp::knowledge {

std::string Error::to_string() const {
  if (line <= 0) return fmt::format("{}: error: {}", file.empty() ? "<task>" : file, message);
  return fmt::format("{}:{}:{}: error: {}", file, line, column, message);
}

}  // namespace kvp::knowledge
