#pragma once
/// @file
/// Parser of the PKS-style language (knowledge/README.md, "Language reference"). Syntax only:
/// names are resolved and checked by compile() (knowledge/compile.h).

#include <expected>
#include <string>
#include <string_view>

#include "knowledge/ast.h"
#include "knowledge/error.h"

namespace kvp::knowledge {

/// Parses a domain file (`domain NAME ...`). `file` names the source in diagnostics.
std::expected<ast::Domain, Error> parse_domain(std::string_view text, const std::string& file);

/// Parses a problem file (`problem NAME for DOMAIN ...`).
std::expected<ast::Problem, Error> parse_problem(std::string_view text, const std::string& file);

/// Reads a whole file; the error has line 0 when it cannot be read.
std::expected<std::string, Error> read_text_file(const std::string& path);

}  // namespace kvp::knowledge
