#pragma once
/// @file
/// From the PKS-style surface language to a grounded Task: name resolution and type checking
/// (unknown symbols, arity and type mismatches, undeclared externs, each reported once with
/// file:line:column), then grounding with static-fact pruning and relaxed reachability.

#include <expected>
#include <string>

#include "knowledge/ast.h"
#include "knowledge/error.h"
#include "knowledge/extern_oracle.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

struct CompiledProblem {
  Task task;
  /// The problem's `oracle:` section, ground (externs are true unless a rule says otherwise).
  SymbolicRules oracle;
  long ground_actions_before_pruning = 0;
};

std::expected<CompiledProblem, Error> compile(const ast::Domain& domain,
                                              const ast::Problem& problem);

/// Only the checks of compile() on the domain (no problem needed): symbols, arities, types.
std::expected<void, Error> check_domain(const ast::Domain& domain);

/// Reads, parses and compiles a domain file and a problem file.
std::expected<CompiledProblem, Error> compile_files(const std::string& domain_path,
                                                    const std::string& problem_path);

}  // namespace kvp::knowledge
