#include "knowledge/pddl/lexer.h"

#include <cctype>

#include <fmt/core.h>

namespace kvp::pddl {

std::expected<std::vector<Token>, Error> tokenize(std::string_view text, const std::string& file) {
  std::vector<Token> tokens;
  int line = 1;
  int column = 1;
  std::size_t i = 0;
  auto advance = [&](std::size_t n) {
    for (std::size_t k = 0; k < n && i < text.size(); ++k, ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
  };
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == ';') {
      while (i < text.size() && text[i] != '\n') advance(1);
      continue;
    }
    if (std::isspace(c)) {
      advance(1);
      continue;
    }
    const Location here{line, column};
    if (c == '(' || c == ')') {
      tokens.push_back(
          {c == '(' ? Token::Kind::kLParen : Token::Kind::kRParen, std::string(1, c), here});
      advance(1);
      continue;
    }
    if (c < 0x20 || c == 0x7f) {
      return std::unexpected(
          make_error(file, here, fmt::format("unexpected control character 0x{:02x}", c)));
    }
    std::string symbol;
    while (i < text.size()) {
      const unsigned char d = static_cast<unsigned char>(text[i]);
      if (std::isspace(d) || d == '(' || d == ')' || d == ';' || d < 0x20 || d == 0x7f) break;
      symbol.push_back(static_cast<char>(std::tolower(d)));
      advance(1);
    }
    tokens.push_back({Token::Kind::kSymbol, std::move(symbol), here});
  }
  tokens.push_back({Token::Kind::kEnd, "", Location{line, column}});
  return tokens;
}

}  // namespace kvp::pddl
