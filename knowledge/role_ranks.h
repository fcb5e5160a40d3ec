#pragma once
/// @file
/// Goal-role tie-break ranks: the order in which the search tries equally good actions, from
/// what the task says about each action's arguments rather than from their names or from the
/// order of the problem's lines.
///
/// Every object gets a role: 0 if the goal mentions it (an argument of a goal query's atom or
/// term, or a goal value), 2 if the initial knowledge of a fluent mentions it (an atom or term
/// some action changes; the object is where something is now), 1 otherwise (a free resource,
/// e.g. a parking place). An action's key is the sequence of its arguments' roles; actions are
/// ranked by key, then by a base order (ids, or the colour-refinement ranks of tie_ranks.h).
/// So among equally helpful moves the search first tries those towards places the goal names,
/// then free places, last the places things start from (moving back there usually undoes a
/// step). Relaxed operators follow their action's rank; facts and atoms keep the base order.
///
/// Why: in stacking with per-block places, the generator's place names sort goal places first,
/// parking places next and start places last, and that order alone made hill-climbing fast;
/// shuffling the object lines made it 9-28x slower (tests/bench/README.md, knowledge, "Issue
/// 15, fourth pass"). The roles give that order for any names and any line order.
///
/// Immutable once built; freely shared.

#include "knowledge/relaxation.h"
#include "knowledge/state.h"
#include "knowledge/tie_ranks.h"

namespace kvp::knowledge {

/// Role of each object (0 goal, 1 other, 2 initial fluent), indexed by ObjectId.
std::vector<int> object_roles(const Task& task);

/// Ranks by goal role, then by `base` (nullptr: ids). O(actions log actions + ops log ops).
TieRanks goal_role_ranks(const RelaxedTask& relaxed, const TieRanks* base);

}  // namespace kvp::knowledge
