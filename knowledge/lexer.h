#pragma once
/// @file
/// Tokenizer of the PKS-style domain language (knowledge/README.md, "Language reference").

#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "knowledge/error.h"

namespace kvp::knowledge {

enum class TokenKind {
  kIdent,    ///< name: letters, digits, `_`, `-` (not first)
  kVar,      ///< `?name`
  kString,   ///< "..." (no escapes but \" and \\)
  kLParen,   ///< (
  kRParen,   ///< )
  kComma,    ///< ,
  kColon,    ///< :
  kAmp,      ///< &
  kBang,     ///< !
  kEq,       ///< =
  kNeq,      ///< !=
  kImplies,  ///< =>
  kStar,     ///< *
  kBar,      ///< |
  kEnd,      ///< end of input
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;
  int line = 1;
  int column = 1;
};

/// Human-readable name of a token kind for diagnostics ("')'", "identifier", ...).
std::string_view token_kind_name(TokenKind kind);

/// Splits `source` into tokens; comments (`#` or `//` to end of line) and whitespace are skipped.
/// The last token is always kEnd. `file` is only used in the error.
std::expected<std::vector<Token>, Error> tokenize(std::string_view source, const std::string& file);

}  // namespace kvp::knowledge
