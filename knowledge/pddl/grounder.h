#pragma once
/// @file
/// Grounding a checked domain/problem pair into a GroundTask (ground_task.h).
///
/// Reachability-based: a relaxed fixpoint (delete effects ignored, negative conditions on
/// fluents assumed satisfiable) over the atoms that may be true initially (known true or
/// uncertain) decides which ground actions and atoms can ever matter. Parameter bindings are
/// enumerated by joining positive precondition atoms against the atoms possible so far, so
/// static predicates (never changed by an effect, e.g. `adj`) prune bindings as they are made;
/// their known atoms are then folded into conditions and do not appear in the task.
/// Uncertain atoms of static predicates stay (constant but unknown).
///
/// @code
///   auto input = kvp::pddl::load_pddl("d.pddl", "p.pddl");
///   auto task = kvp::pddl::ground(*input);   // std::expected<GroundTask, Error>
/// @endcode

#include <cstddef>
#include <expected>

#include "knowledge/pddl/error.h"
#include "knowledge/pddl/ground_task.h"
#include "knowledge/pddl/load.h"

namespace kvp::pddl {

struct GroundingOptions {
  /// Limit on complete parameter bindings considered per reachability pass; beyond it the
  /// grounder gives up with an error rather than exhausting memory.
  std::size_t max_bindings_per_pass = 20'000'000;
};

/// Grounds `input` (which must have passed the checker). Pure function; thread-safe.
[[nodiscard]] std::expected<GroundTask, Error> ground(const PddlInput& input,
                                                      const GroundingOptions& options = {});

}  // namespace kvp::pddl
