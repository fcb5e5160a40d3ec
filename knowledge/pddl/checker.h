#pragma once
/// @file
/// Name and arity checking of a parsed domain and problem.
///
/// Reports the first undefined type, predicate, constant/object or variable, arity mismatch,
/// duplicate declaration or incompatible argument type as one Error located at the offending
/// node. Non-fatal findings (for example a problem naming another domain) are warnings.

#include <expected>
#include <vector>

#include "knowledge/pddl/ast.h"
#include "knowledge/pddl/error.h"

namespace kvp::pddl {

/// Non-fatal findings of a successful check.
struct CheckReport {
  std::vector<Error> warnings;
};

/// Checks a domain on its own.
[[nodiscard]] std::expected<CheckReport, Error> check_domain(const Domain& domain);

/// Checks a problem against its (already checked) domain.
[[nodiscard]] std::expected<CheckReport, Error> check_problem(const Domain& domain,
                                                              const Problem& problem);

}  // namespace kvp::pddl
