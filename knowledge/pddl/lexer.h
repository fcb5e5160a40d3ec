#pragma once
/// @file
/// Tokenizer for PDDL: parentheses and symbols, `;` comments, case folded to lower case.

#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "knowledge/pddl/error.h"

namespace kvp::pddl {

/// One token. Symbols hold names (`at`), variables (`?x`), keywords (`:action`) and operators
/// (`-`, `=`), all folded to lower case because PDDL names are case-insensitive.
struct Token {
  enum class Kind { kLParen, kRParen, kSymbol, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;
  Location where;
};

/// Splits `text` into tokens; the last token is always kEnd (positioned after the input).
/// Fails only on bytes that cannot start a token (control characters other than whitespace).
/// @param file name used in error messages only.
[[nodiscard]] std::expected<std::vector<Token>, Error> tokenize(std::string_view text,
                                                                const std::string& file);

}  // namespace kvp::pddl
