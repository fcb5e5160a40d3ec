#pragma once
/// @file
/// Plan validation, independent of the search: executes a plan tree at the knowledge level
/// over every branch (semantics.h only) and reports the first failing step with the reason.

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
  long paths = 0;  ///< goal leaves reached (over the unfolded tree, up to memoization)
  long steps = 0;  ///< steps executed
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
