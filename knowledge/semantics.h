#pragma once
/// @file
/// PKS semantics over a grounded Task: evaluating queries, applying actions, sensing outcomes,
/// Kx inference. Shared by the planner and the validator (the validator does not use any of
/// the search code).
///
/// Rules (KVP-DESIGN.md section 3):
///  - K(p) iff p is known true; Kw(p) iff p is known (either way) or p is in Kw; Kv(t) iff t's
///    value is known or t is in Kv. K(t = [t]) for the run-time variable of t holds iff Kv(t).
///  - Effects are all computed in the state before the action (conditional effects too);
///    deletions are applied before additions.
///  - A Kf effect on p retires Kw(p) and every Kx set containing p (the world changed); a Kf
///    effect on t retires Kv(t). A Kw/Kv addition by the same action survives (sensing).
///  - Kx inference: one literal of a set known true makes the others known false; all but one
///    known false makes the last known true. Sets fully decided are retired.

#include <optional>
#include <string>

#include "knowledge/state.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

/// Evaluates extern atoms for the semantics functions (the planner and validator pass an
/// ExternCache, knowledge/extern_oracle.h).
class ExternEvaluator {
 public:
  virtual ~ExternEvaluator() = default;
  virtual bool holds(ExternAtomId e, const KnowledgeState& s) = 0;
};

/// `ext` may be null: extern conditions then do not hold.
bool holds(const Task& task, const Condition& c, const KnowledgeState& s, ExternEvaluator* ext);
bool holds_all(const Task& task, const std::vector<Condition>& cs, const KnowledgeState& s,
               ExternEvaluator* ext);
bool holds(const Task& task, const Implication& i, const KnowledgeState& s, ExternEvaluator* ext);
bool goal_holds(const Task& task, const KnowledgeState& s, ExternEvaluator* ext);

/// Null when `a` is applicable in `s`, else the first failing precondition, e.g.
/// "K(handEmpty) does not hold".
std::optional<std::string> why_not_applicable(const Task& task, ActionId a, const KnowledgeState& s,
                                              ExternEvaluator* ext);
bool applicable(const Task& task, ActionId a, const KnowledgeState& s, ExternEvaluator* ext);

/// The successor of `s` under `a` (preconditions are not checked). Conditions of conditional
/// effects may use externs (evaluated through `ext` in `s`).
KnowledgeState apply(const Task& task, ActionId a, const KnowledgeState& s, ExternEvaluator* ext);

/// True iff a branch on `p` is possible in `s`: Kw(p) holds and p is not known.
bool can_branch(const KnowledgeState& s, AtomId p);
/// The child of a branch on p with outcome `value` (p becomes known, Kx inference applied);
/// nullopt if the outcome contradicts Kx knowledge.
std::optional<KnowledgeState> branch(const Task& task, const KnowledgeState& s, AtomId p,
                                     bool value);

/// Applies Kx inference to a fixpoint; false on contradiction (a set with no possible literal).
bool apply_kx_inference(const Task& task, KnowledgeState& s);

}  // namespace kvp::knowledge
