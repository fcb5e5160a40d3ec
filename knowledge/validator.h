#pragma once
/// @file
/// Plan validation, independent of the search: executes a plan tree at the knowledge level
/// over every branch (semantics.h only) and reports the first failing step with the reason.
///
/// The plan is walked as the DAG it is stored as: a node with several parents is validated once
/// per distinct projection of the knowledge state onto what its sub-plan reads (preconditions,
/// forallK instances, effect conditions, branch atoms, the goal, extern footprints; all Kx
/// atoms when the task has Kx sets; the whole state for an extern without a footprint). The
/// verdict of a sub-plan depends only on that projection, so the cost is proportional to the
/// stored nodes times the distinct projections reaching them (FORCE SENSING n = 20: 2^20
/// leaves, about 5n visits). Not thread safe per call; calls on different plans may run in
/// parallel (they share nothing but the task, read-only, and the oracle, which must then be).

#include <string>
#include <vector>

#include "knowledge/extern_oracle.h"
#include "knowledge/plan_tree.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

struct ValidationResult {
  bool ok = false;
  /// For a failure: "step 7 pickUp(b1, s_b1) [isSpillable(c1)=false]: K(handEmpty) does not
  /// hold" (the bracket lists the branch outcomes on the way).
  std::string message;
  int failing_node = -1;
  long paths = 0;  ///< goal leaves of the unfolded tree (exact; saturates near 2^60)
  long steps = 0;  ///< nodes executed (once per distinct projection at a shared node)
};

struct ValidatorOptions {
  long max_steps = 100'000'000;  ///< give up (ok = false, message says so) beyond this
  /// Validate from this state instead of the task's initial state (not owned). The server uses
  /// it for plans made from the knowledge reached during execution.
  const KnowledgeState* start = nullptr;
};

ValidationResult validate(const Task& task, const PlanTree& plan, ExternOracle& oracle,
                          const ValidatorOptions& options = {});

}  // namespace kvp::knowledge
