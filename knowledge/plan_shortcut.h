#pragma once
/// @file
/// Window shortcuts: a plan post-processing pass that replaces a short stretch of a linear
/// action sequence by a shorter reordering of its own actions reaching exactly the same
/// knowledge state.
///
/// Greedy action elimination (planner_and_or.cc) only drops steps. It cannot repair a detour
/// such as "go to A, perceive x, go to B, perceive y, go back to A, pick up x", where the fix
/// is to perceive y first: no single dropped step (and the later steps it disables) leaves a
/// valid plan. Here, for every position i, a breadth-first search over the actions of the next
/// `window` steps, from the state before step i, looks for a state equal to the one after some
/// later step j in fewer than j - i actions; the longest saving wins and is applied, and the
/// search repeats from the same position. Because the state after the replaced stretch is
/// identical, every later step, branch and sub-plan stays valid unchanged: the pass can only
/// shorten a plan, never break it. It reads only the task's semantics and the sequence, never
/// object names or ids, so for a renamed task it does the same.
///
/// Cost per position: at most the distinct reorderings of `window` actions (each state once),
/// usually a few dozen applications (tests/bench/README.md, "Issue 15, fifth pass").
///
/// Thread safety: none of its own; `ext` is used from the calling thread only.

#include <functional>
#include <vector>

#include "knowledge/semantics.h"
#include "knowledge/state.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

struct ShortcutStats {
  long shortcuts = 0;     ///< stretches replaced
  long steps_saved = 0;   ///< actions removed in total
  long applications = 0;  ///< actions applied by the searches
};

/// The state a step leads to; the planner's includes the closure under automatic actions
/// (GroundAction::automatic), which apply() alone leaves out. Called only for applicable
/// actions.
using StepFunction = std::function<KnowledgeState(ActionId, const KnowledgeState&)>;

/// `actions` must be applicable in sequence from `start`; the result is too, is no longer, and
/// ends in the same state. `window` (>= 2) bounds the stretch length; `stop` (may be empty) is
/// polled once per position and ends the pass early with what was found so far. `step` (empty:
/// apply()) replays every action, so "the same state" is the state under that semantics.
std::vector<ActionId> shortcut_windows(const Task& task, const KnowledgeState& start,
                                       std::vector<ActionId> actions, ExternEvaluator* ext,
                                       int window, const std::function<bool()>& stop,
                                       ShortcutStats* stats = nullptr,
                                       const StepFunction& step = {});

}  // namespace kvp::knowledge
