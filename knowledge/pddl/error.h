#pragma once
/// @file
/// Source locations and the one error type of the PDDL front end.

#include <string>
#include <string_view>

namespace kvp::pddl {

/// A position in a source file: 1-based line and column (column counts bytes).
/// Line 0 means "no position" (for example an error about a whole file).
struct Location {
  int line = 0;
  int column = 0;
};

/// A diagnostic: what went wrong and where. Value type, freely copyable.
struct Error {
  std::string file;     ///< Path as given by the caller (may be a pseudo name such as "<string>").
  Location where;       ///< Position of the offending token or node.
  std::string message;  ///< Lower-case message without location, e.g. "undefined predicate 'at'".

  /// The canonical single-line form `file:line:column: error: message`
  /// (`file: error: message` when there is no position).
  /// @param severity the word after the location: "error" or "warning".
  [[nodiscard]] std::string to_string(std::string_view severity = "error") const;
};

/// Builds an Error; shorthand used throughout the front end.
[[nodiscard]] Error make_error(const std::string& file, Location where, std::string message);

}  // namespace kvp::pddl
