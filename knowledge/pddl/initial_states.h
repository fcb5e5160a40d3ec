#pragma once
/// @file
/// The initial states consistent with a task's :init: every assignment of the `unknown` atoms
/// under which each `oneof` has exactly one true literal and each clause at least one.
///
/// Enumeration is a depth-first search with unit propagation over those constraints, so it
/// only visits consistent states and can stop after any number of them. Sampling runs the same
/// search with random decisions (from a caller-owned, seeded generator) and returns the first
/// state found; this is not uniform over the states, but every state has a chance.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "knowledge/pddl/ground_task.h"

namespace kvp::pddl {

/// A state: one bool per atom of the task.
using State = std::vector<bool>;

/// Holds a reference to the task, which must outlive it. Const methods are thread-safe.
class InitialStates {
 public:
  explicit InitialStates(const GroundTask& task);

  struct Outcome {
    std::size_t visited = 0;  ///< States passed to the visitor.
    bool complete = false;    ///< True when every consistent state was visited.
  };

  /// Visits consistent states in a fixed order until `limit` were visited, all were, or
  /// `visit` returns false.
  Outcome enumerate(std::size_t limit, const std::function<bool(const State&)>& visit) const;

  /// One consistent state chosen at random, or nullopt when there is none.
  [[nodiscard]] std::optional<State> sample(std::mt19937_64& rng) const;

  /// Counts consistent states, stopping at `limit` (returns `limit` when there are more).
  [[nodiscard]] std::size_t count(std::size_t limit) const;

 private:
  struct Entry {
    int var = -1;  // index into vars_, or -1 for an atom with a fixed value
    bool positive = true;
    bool fixed_value = false;
  };
  struct Constraint {
    bool exactly_one = false;
    std::vector<Entry> entries;
  };
  class Search;

  const GroundTask& task_;
  std::vector<int> vars_;  // atom of each variable
  std::vector<Constraint> constraints_;
  std::vector<std::vector<int>> watch_;  // constraints of each variable
  State fixed_;                          // values of non-variable atoms
};

}  // namespace kvp::pddl
