#pragma once
/// @file
/// Why no plan was found: which goal conditions the delete relaxation cannot reach, what
/// single piece of initial knowledge would make them reachable, and which extern checks
/// (failing in the start state and in every state the search evaluated them in) block the
/// actions that would achieve them.
///
/// @code
///   RelaxedTask relaxed(task);
///   ExternCache cache(task, oracle);
///   FailureExplanation e = explain_failure(relaxed, task.initial_state(), cache);
///   fmt::print("{}\n", e.to_string());
///   // "no relaxed plan reaches K(handEmpty), K(getObjectLocation(b1) = g_b1); each becomes
///   //  reachable with K(handEmpty) in the initial knowledge"
/// @endcode
///
/// Cost: a few relaxed reachability passes (linear in the relaxed task) plus one per candidate
/// missing fact (at most kMaxCandidates). Not thread safe (uses the cache).

#include <string>
#include <vector>

#include "knowledge/extern_oracle.h"
#include "knowledge/relaxation.h"
#include "knowledge/state.h"

namespace kvp::knowledge {

struct FailureExplanation {
  /// The planner's verdict: true when the search was exhaustive (no plan exists), false when a
  /// limit stopped it (explain_failure leaves it false; the planner sets it).
  bool search_complete = false;
  /// Goal conditions no relaxed plan reaches, with every extern assumed to hold.
  std::vector<std::string> unreachable_goals;
  /// Facts each of which, added to the start state alone, makes every goal relaxed-reachable
  /// (e.g. a forgotten `K(handEmpty)`).
  std::vector<std::string> missing;
  /// Goal conditions reachable with optimistic externs but not with the externs that fail in
  /// the start state and held in no state the search evaluated them in.
  std::vector<std::string> blocked_goals;
  /// `extern(args): payload` for the failing checks of the actions that would achieve them.
  std::vector<std::string> failed_externs;
  /// One line. When every goal is reachable in the relaxation (with the externs as answered),
  /// it says so: the failure then comes from interference between actions (deletions,
  /// negative preconditions), which the relaxation ignores.
  std::string to_string() const;
};

inline constexpr int kMaxCandidates = 64;

FailureExplanation explain_failure(const RelaxedTask& relaxed, const KnowledgeState& start,
                                   ExternCache& cache);

}  // namespace kvp::knowledge
