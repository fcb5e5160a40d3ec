#pragma once
// The exact optimum of a stacking instance beyond the reach of exhaustive search, from its
// deadlocks (the Blocksworld result of Gupta & Nau 1992, adapted to this domain's private park
// locations).
//
// The "once" graph has a vertex per block and an edge u -> v when, if both move only once
// (straight to their goals), u's move must come first: u sits on v at the start (A), u is under
// v in the goal (B), or u starts on v's goal spot (C). With F(x), L(x) the times of x's first
// and last pick-up, the edges force F(u) < F(v) (A), L(u) < L(v) (B), F(u) < L(v) (C) in every
// plan. Going round a cycle these chain into a contradiction unless some block x on it has
// F(x) < L(x), i.e. moves twice, *and* the cycle enters x by B or C (bounding L(x)) and leaves
// it by A or C (using F(x)): a block on a cycle at any other position does not break it.
//
// So: give each block in a set S two events (first: to its park, last: to its goal) and each
// other block one; the edges join the events they constrain. If this event graph is acyclic its
// topological order is a plan of n + |S| pick-ups (parks are free, private and on the table),
// and every plan's set of blocks moved more than once makes it acyclic. The optimum is
// therefore n + the smallest such S, found here by branch and bound over the cycles. A minimum
// feedback vertex set of the once graph (any vertex breaks a cycle) is a lower bound on |S|,
// kept to show where the two differ. Every schedule is replayed with the move rules of
// optimum_exact (move_allowed).

#include <utility>
#include <vector>

#include "stacking_families.h"

namespace kvp::bench {

/// One abstract pick-up and put-down: block index and target role (1 goal, 2 park).
struct BlockMove {
  int block = 0;
  int role = 1;
};

struct DeadlockOptimum {
  /// n + the smallest S whose event graph is acyclic: the optimum when `complete`, else the
  /// best plan found (an upper bound).
  int optimum = -1;
  /// The proven lower bound: `optimum` when `complete`, else lower (disjoint cycles found).
  int lower = -1;
  /// n + a minimum feedback vertex set of the once graph, a lower bound on the optimum
  /// (when not `fvs_complete`: n + the disjoint cycles found at the root).
  int fvs_bound = -1;
  std::vector<int> parked;       // S: the blocks moved twice, ascending
  std::vector<BlockMove> moves;  // the schedule: n + |S| moves, checked by replay_moves
  bool complete = false;         // optimum == lower: proven
  bool fvs_complete = false;     // the feedback vertex set search did
  long nodes = 0;                // branch-and-bound nodes of both searches
};

/// How the smallest S is searched on each strongly connected component of the once graph:
/// branch and bound over the cycles (kCycles: few blocks parked), a max-clique search for the
/// once-moved complement (kOnceMoved: few blocks moved once), or the complement first and the
/// cycles when it stops at the node limit with the bounds apart (kBoth).
enum class DeadlockMethod { kCycles, kOnceMoved, kBoth };

/// The optimum and the feedback vertex set bound; each search for S stops after `node_limit`
/// nodes per component, the one for the feedback vertex set after min(node_limit, 2000).
/// Deterministic.
DeadlockOptimum optimum_by_deadlocks(const StackingInstance& inst, long node_limit = 20'000,
                                     DeadlockMethod method = DeadlockMethod::kBoth);

/// Plays `moves` from the initial stacks under move_allowed; the number of moves when every
/// move is legal and every block ends on its goal, -1 otherwise.
int replay_moves(const StackingInstance& inst, const std::vector<BlockMove>& moves);

}  // namespace kvp::bench
