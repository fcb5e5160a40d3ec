#pragma once
/// @file
/// Reading, parsing and checking a domain/problem pair from files in one call.

#include <expected>
#include <string>
#include <vector>

#include "knowledge/pddl/ast.h"
#include "knowledge/pddl/error.h"

namespace kvp::pddl {

/// A checked domain and problem, with the checker's warnings.
struct PddlInput {
  Domain domain;
  Problem problem;
  std::vector<Error> warnings;
};

/// Reads a whole file. Fails with `path: error: cannot read file` when it cannot be opened.
[[nodiscard]] std::expected<std::string, Error> read_text_file(const std::string& path);

/// Parses and checks a domain given as text.
[[nodiscard]] std::expected<Domain, Error> load_domain_text(std::string_view text,
                                                            const std::string& file);

/// Reads, parses and checks both files; the first error wins.
[[nodiscard]] std::expected<PddlInput, Error> load_pddl(const std::string& domain_path,
                                                        const std::string& problem_path);

/// Same as load_pddl on texts already in memory (`*_file` are the names used in messages).
[[nodiscard]] std::expected<PddlInput, Error> load_pddl_text(std::string_view domain_text,
                                                             const std::string& domain_file,
                                                             std::string_view problem_text,
                                                             const std::string& problem_file);

}  // namespace kvp::pddl
