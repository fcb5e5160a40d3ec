#include "knowledge/lexer.h"

#include <fmt/format.h>

namespace kvp::knowledge {

std::string_view token_kind_name(TokenKind kind) {
  switch (kind) {
    case TokenKind::kIdent:
      return "identifier";
    case TokenKind::kVar:
      return "variable";
    case TokenKind::kString:
      return "string";
    case TokenKind::kLParen:
      return "'('";
    case TokenKind::kRParen:
      return "')'";
    case TokenKind::kComma:
      return "','";
    case TokenKind::kColon:
      return "':'";
    case TokenKind::kAmp:
      return "'&'";
    case TokenKind::kBang:
      return "'!'";
    case TokenKind::kEq:
      return "'='";
    case TokenKind::kNeq:
      return "'!='";
    case TokenKind::kImplies:
      return "'=>'";
    case TokenKind::kStar:
      return "'*'";
    case TokenKind::kBar:
      return "'|'";
    case TokenKind::kEnd:
      return "end of input";
  }
  return "token";
}

namespace {
bool ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9') || c == '-'; }
}  // namespace

std::expected<std::vector<Token>, Error> tokenize(std::string_view src, const std::string& file) {
  std::vector<Token> out;
  int line = 1, col = 1;
  size_t i = 0;
  auto advance = [&](size_t n) {
    for (size_t k = 0; k < n && i < src.size(); ++k, ++i) {
      if (src[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
  };
  auto push = [&](TokenKind kind, size_t len) {
    out.push_back(Token{kind, std::string(src.substr(i, len)), line, col});
    advance(len);
  };
  while (i < src.size()) {
    char c = src[i];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      advance(1);
      continue;
    }
    if (c == '#' || (c == '/' && i + 1 < src.size() && src[i + 1] == '/')) {
      while (i < src.size() && src[i] != '\n') advance(1);
      continue;
    }
    if (ident_start(c)) {
      size_t j = i;
      while (j < src.size() && ident_char(src[j])) ++j;
      push(TokenKind::kIdent, j - i);
      continue;
    }
    if (c == '?') {
      size_t j = i + 1;
      if (j >= src.size() || !ident_start(src[j]))
        return std::unexpected(Error{file, line, col, "expected a variable name after '?'"});
      while (j < src.size() && ident_char(src[j])) ++j;
      push(TokenKind::kVar, j - i);
      continue;
    }
    if (c == '"') {
      int l0 = line, c0 = col;
      std::string text;
      advance(1);
      while (true) {
        if (i >= src.size() || src[i] == '\n')
          return std::unexpected(Error{file, l0, c0, "unterminated string"});
        if (src[i] == '"') break;
        if (src[i] == '\\' && i + 1 < src.size() && (src[i + 1] == '"' || src[i + 1] == '\\')) {
          advance(1);
        }
        text.push_back(src[i]);
        advance(1);
      }
      advance(1);
      out.push_back(Token{TokenKind::kString, std::move(text), l0, c0});
      continue;
    }
    auto next = [&](char d) { return i + 1 < src.size() && src[i + 1] == d; };
    switch (c) {
      case '(':
        push(TokenKind::kLParen, 1);
        continue;
      case ')':
        push(TokenKind::kRParen, 1);
        continue;
      case ',':
        push(TokenKind::kComma, 1);
        continue;
      case ':':
        push(TokenKind::kColon, 1);
        continue;
      case '&':
        push(TokenKind::kAmp, 1);
        continue;
      case '*':
        push(TokenKind::kStar, 1);
        continue;
      case '|':
        push(TokenKind::kBar, 1);
        continue;
      case '!':
        if (next('='))
          push(TokenKind::kNeq, 2);
        else
          push(TokenKind::kBang, 1);
        continue;
      case '=':
        if (next('>'))
          push(TokenKind::kImplies, 2);
        else
          push(TokenKind::kEq, 1);
        continue;
      default:
        break;
    }
    unsigned char uc = static_cast<unsigned char>(c);
    std::string shown =
        (uc >= 0x20 && uc < 0x7f) ? fmt::format("'{}'", c) : fmt::format("byte 0x{:02x}", uc);
    return std::unexpected(Error{file, line, col, fmt::format("unexpected character {}", shown)});
  }
  out.push_back(Token{TokenKind::kEnd, "", line, col});
  return out;
}

}  // namespace kvp::knowledge
