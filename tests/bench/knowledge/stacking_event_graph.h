#pragma once
// The precedence graphs of stacking_deadlocks.h: the "once" graph over blocks (an edge u -> v
// when u's move must come first if both move only once) and, for a set of blocks moved twice,
// its event graph (first(x) = x, last(x) = x + n for a block moved twice, else x).

#include <vector>

#include "stacking_families.h"

namespace kvp::bench {

// A: u sits on v at the start; B: u is under v in the goal; C: u starts on v's goal spot;
// kSplit: a parked block's first event (to its park) before its last (to its goal).
enum class OnceEdgeKind { kAbove, kGoalBelow, kGoalSpot, kSplit };

struct OnceEdge {
  int u = 0, v = 0;
  OnceEdgeKind kind = OnceEdgeKind::kAbove;
};

/// The once graph's edges (A, B, C) of an instance.
std::vector<OnceEdge> once_edges(const SpotLayout& l);

/// Whether the event graph is acyclic when exactly the blocks with once[x] move once and the
/// others twice. O(n + edges).
bool events_acyclic(int n, const std::vector<OnceEdge>& edges, const std::vector<char>& once);

/// The strongly connected components of the once graph with more than one block, each sorted.
/// Every cycle of an event graph maps onto a closed walk of the once graph, so it lies in one
/// component, and only blocks of that component break it: the components are independent.
std::vector<std::vector<int>> once_components(int n, const std::vector<OnceEdge>& edges);

/// The edges inside `members`, relabelled 0..members.size()-1.
std::vector<OnceEdge> restrict_once_edges(const std::vector<OnceEdge>& edges,
                                          const std::vector<int>& members, int n);

}  // namespace kvp::bench
