#pragma once
/// @file
/// Diagnostics of the knowledge layer: one error with its source position.

#include <string>

namespace kvp::knowledge {

/// A diagnostic for bad input. `file`, `line` and `column` (both 1-based) locate it in the
/// source text; line 0 means "no position" (e.g. an error in a task built through the API).
struct Error {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;

  /// `file:line:column: error: message` (the form compilers print, so editors can jump to it).
  std::string to_string() const;
};

}  // namespace kvp::knowledge
