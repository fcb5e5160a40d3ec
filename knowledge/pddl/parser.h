#pragma once
/// @file
/// Syntax of PDDL domains and problems (CLG dialect, see README.md) into the AST of ast.h.
///
/// Parsing is purely syntactic: names are not resolved here (see checker.h). The first
/// problem found is returned as one Error; the parser never throws on bad input.
///
/// @code
///   auto domain = kvp::pddl::parse_domain(text, "d.pddl");
///   if (!domain) std::cerr << domain.error().to_string() << "\n";
/// @endcode

#include <cstddef>
#include <expected>
#include <string>
#include <string_view>

#include "knowledge/pddl/ast.h"
#include "knowledge/pddl/error.h"

namespace kvp::pddl {

/// Most parentheses open at once. Deeper input is rejected with a located error ("nesting too
/// deep") at the first parenthesis beyond the bound, never a stack overflow.
inline constexpr std::size_t kMaxParseDepth = 200;

/// Parses `(define (domain ...) ...)`. @param file name recorded in the AST and in errors.
[[nodiscard]] std::expected<Domain, Error> parse_domain(std::string_view text,
                                                        const std::string& file);

/// Parses `(define (problem ...) ...)`. @param file name recorded in the AST and in errors.
[[nodiscard]] std::expected<Problem, Error> parse_problem(std::string_view text,
                                                          const std::string& file);

}  // namespace kvp::pddl
