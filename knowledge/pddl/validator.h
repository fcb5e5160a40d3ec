#pragma once
/// @file
/// An independent validator of branching plans on PDDL semantics.
///
/// It uses only the ground task (grounder.h), never the planner: each initial state consistent
/// with :init (initial_states.h) is simulated through the plan. At an action node the
/// precondition must hold; conditional effects are evaluated in the state before the action;
/// deletes are applied before adds. At an observation node the sensing action is applied and
/// the sensed atom's value in the resulting state selects the branch. An observation node may
/// instead name an atom (the knowledge layer's form: a sensing step, then a box on the atom):
/// the branch then follows that atom's value, which must have been observed earlier on the
/// same run and not changed since (else the plan would peek at hidden state). Every run must
/// end at a
/// goal leaf (or at the end of a linear segment) with the goal true. When there are more
/// consistent initial states than `max_enumerated`, the first `max_enumerated` (in search
/// order) are checked and then `samples` more are drawn with a seeded generator; the result
/// says whether the check was exhaustive.
///
/// @code
///   auto result = kvp::pddl::validate(task, plan);
///   if (result && !result->valid) std::cout << result->failure->to_string() << "\n";
/// @endcode

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "knowledge/pddl/error.h"
#include "knowledge/pddl/ground_task.h"
#include "knowledge/pddl/plan_tree.h"

namespace kvp::pddl {

/// A claim that observing `observed` tells the value of `informed` (translate.h's observation
/// links): the claim holds after an action of `assigners` (p := q), or of `establishers` applied
/// while `observed` was false ((when q p) then makes p equal q), until any other action with
/// an effect on either atom. Atom and action ids are the GroundTask's.
struct BranchSource {
  int observed = 0;
  int informed = 0;
  std::vector<std::size_t> establishers;
  std::vector<std::size_t> assigners;
};

struct ValidationOptions {
  std::size_t max_enumerated = 20'000;  ///< Exhaustive up to this many initial states.
  std::size_t samples = 2'000;          ///< Extra random states beyond that bound.
  std::uint64_t seed = 1;               ///< Seed of the sampling generator.
  std::size_t max_steps = 1'000'000;    ///< Per run; more means a cycle in the plan.
  /// Branch sources beyond the atom itself: a branch on `informed` may use an observation of
  /// `observed` made while the source's claim holds (tracked on each run from the actions
  /// taken), as long as `informed` has not changed since. At each such observation the
  /// validator checks that the two atoms really are equal, so a wrong claim is a failure.
  std::vector<BranchSource> branch_sources;
  /// Not owned; checked between initial states. When it becomes true the validation stops
  /// with ValidationResult::cancelled (neither valid nor a failure).
  const std::atomic<bool>* cancel = nullptr;
};

/// Why the plan fails, on which initial state, along which path.
struct ValidationFailure {
  std::string reason;                     ///< e.g. "precondition of (dunk p2 b t) is false: ..."
  int node = -1;                          ///< Plan node where it failed (-1: none).
  std::vector<std::string> initial_true;  ///< The initially unknown atoms true in that state.
  std::vector<std::string> trace;         ///< Steps taken, e.g. "(sense p1 b) -> false".

  /// Multi-line human-readable report.
  [[nodiscard]] std::string to_string() const;
};

struct ValidationResult {
  bool valid = false;
  std::size_t states_checked = 0;
  bool exhaustive = false;                   ///< Every consistent initial state was checked.
  std::optional<ValidationFailure> failure;  ///< The first failure found, when !valid.
  bool cancelled = false;  ///< Stopped by ValidationOptions::cancel: valid is false, no failure.
};

/// Validates `plan` on `task`. Fails (Error) only on a malformed plan: a node index out of
/// range. A task with no consistent initial state gives valid=false with that reason.
/// Pure function; thread-safe.
[[nodiscard]] std::expected<ValidationResult, Error> validate(
    const GroundTask& task, const PlanTree& plan, const ValidationOptions& options = {});

}  // namespace kvp::pddl
