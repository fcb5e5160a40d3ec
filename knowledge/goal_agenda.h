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
///
/// `latest` places each goal in the latest tier its orders allow (as late as possible: one
/// tier before the earliest goal that must follow it, the last tier if none must) instead of
/// the earliest (as soon as possible: one tier after the latest goal that must precede it).
/// The number of tiers and every order are the same; only goals with slack move. Exception: a
/// goal one of whose relaxed achievers also achieves a goal of an earlier tier (neither true in
/// `init`) stays with that goal, so a held object is put in place together with emptying the
/// hand rather than set down anywhere first. Why it
/// matters (tests/bench/README.md, "Issue 15, sixth pass"): in a stack rearrangement, a
/// block whose goal place lies under another stack was a first-tier goal, so the first search
/// dug that stack out completely and parked every block of it; placed late, the stack it must
/// carry is built first, most blocks go straight to their goal, and the random stacks n = 12
/// seed 4 take 18 pick-ups (the optimum) instead of 23.
std::vector<std::vector<int>> goal_agenda(const RelaxedTask& relaxed, const KnowledgeState& init,
                                          bool latest = false);

}  // namespace kvp::knowledge
