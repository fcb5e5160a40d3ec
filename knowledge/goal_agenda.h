#pragma once
/// @file
/// Goal ordering derived from the domain: a goal agenda (Koehler & Hoffmann) whose order comes
/// from backchained landmarks (Hoffmann, Porteous & Sebastia 2004): a fact is a landmark of g
/// if every relaxed achiever of g (reachable from the initial state) needs it, recursively.
/// A goal g1 that is a landmark of another goal g2 must hold when g2 is first achieved, so g1
/// comes first. Goal names and their textual order play no part except as a final tie-break
/// (ties keep the problem's order, which makes the result deterministic).

#include <vector>

#include "knowledge/relaxation.h"
#include "knowledge/state.h"

namespace kvp::knowledge {

/// Tiers of goal indices (into Task::goal()): tier k holds goals whose landmark predecessors
/// are all in tiers < k. Goals the relaxation ignores (negative queries) go to the last tier.
/// The necessary (landmark) orders are merged with goal-consistent preferences (achievers
/// that would rest on something the goal must change are set aside) when the union is
/// acyclic. With no ordering found the result is one tier with every goal.
std::vector<std::vector<int>> goal_agenda(const RelaxedTask& relaxed, const KnowledgeState& init);

}  // namespace kvp::knowledge
