#pragma once
/// @file
/// An exact, complete fallback for small tasks: AND-OR search over explicit belief states
/// (sets of world states) on the PDDL semantics of the ground task, no knowledge-level
/// translation. solve_pddl runs it when the knowledge-level search is exhausted but the
/// translation approximated something (localize: every move is a conditional effect on the
/// unknown position), so that "no plan found (incomplete)" becomes a plan or a proof.
///
/// Semantics (as the validator's): an action applies to a belief when its precondition holds
/// in every world; conditional effects see the world before the action, deletes then adds; a
/// sensing action splits the belief by the sensed atom's value after its effects. The search
/// is the knowledge planner's scheme on beliefs: a best-first search for a path through one
/// outcome of each sensing step, then the other outcomes solved recursively; an outcome that
/// has no plan is marked dead and the path searched again. "Unsolvable" is claimed only when
/// every search was exhaustive and no failure came from a cycle or the nesting bound.
///
/// Thread safety: belief_search() uses only its arguments; the cancel flag may be set from
/// any thread.

#include <atomic>
#include <cstddef>
#include <string>

#include "knowledge/pddl/ground_task.h"
#include "knowledge/pddl/plan_tree.h"

namespace kvp::pddl {

struct BeliefSearchOptions {
  /// Run only when :init has at most this many consistent initial states (a belief holds up
  /// to that many worlds).
  std::size_t max_initial_states = 20'000;
  /// Bound on the memory held, bytes (estimated: the interned worlds with their successor
  /// tables, plus the beliefs of the current best-first searches); beyond it the search stops
  /// with kLimit.
  std::size_t max_bytes = std::size_t{1} << 30;
  int max_nesting = 2000;                     ///< Nested branch outcomes (recursion depth).
  const std::atomic<bool>* cancel = nullptr;  ///< Not owned; checked once per expansion.
};

enum class BeliefStatus {
  kSolved,      ///< `plan` reaches the goal from every initial state.
  kUnsolvable,  ///< Proven: every search was exhaustive, no plan exists.
  kIncomplete,  ///< No plan found, nothing proven (a cycle or the nesting bound was involved).
  kLimit,       ///< Cancelled, or max_bytes reached.
  kTooLarge,    ///< More initial states than max_initial_states: not run.
};

struct BeliefSearchResult {
  BeliefStatus status = BeliefStatus::kTooLarge;
  /// kSolved: PDDL actions; a sensing step is an action node followed by an observe node
  /// naming the sensed atom (the form solve_pddl's plans have), shared sub-plans as a DAG.
  PlanTree plan;
  std::size_t initial_states = 0;  ///< Counted up to max_initial_states + 1.
  long expanded = 0, generated = 0;
  std::size_t worlds = 0;  ///< Distinct world states interned.
  std::string summary;     ///< One line: what ran and how it ended.
};

[[nodiscard]] BeliefSearchResult belief_search(const GroundTask& task,
                                               const BeliefSearchOptions& options = {});

}  // namespace kvp::pddl
