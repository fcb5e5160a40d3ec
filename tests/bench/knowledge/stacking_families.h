#pragma once
// Stacking problems for the benchmark: seeded random configurations and structured families of
// n blocks over a few stack positions, written in the KVP language for
// deploy/domains/mobile_manipulation.kvp exactly as deploy/domains/generate.py writes them
// (every block has its own start s_, goal g_ and park p_ location), plus the optimum number of
// pick-ups (exhaustive search over the abstract block moves for small n, a formula for the
// structured families, a lower bound otherwise).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace kvp::bench {

/// Stacks bottom to top: (position name, block indices 0..n-1).
using Stacks = std::vector<std::pair<std::string, std::vector<int>>>;

struct StackingInstance {
  std::string family;
  int n = 0;
  Stacks init, goal;
  /// Proven optimum for the structured families (-1: unknown, see optimum_exact / lower_bound).
  int known_optimum = -1;
};

/// Families: "seed" (generate.py's default: b1 beside the stack b2..bn, goal b1 under it),
/// "reverse" (one stack turned upside down in place), "transfer" (a stack moved to another
/// position, order kept), "transfer-reversed" (moved and reversed), "random" (uniformly random
/// initial and goal stacks over 3 positions, from `seed`).
StackingInstance make_family(const std::string& family, int n, uint64_t seed);

/// The problem text. `names[i]` is block i's name (default b1..bn); with `shuffle_seed` != 0
/// the object list, the init lines and the goal conjuncts are shuffled.
std::string problem_text(const StackingInstance& inst, const std::vector<std::string>& names = {},
                         uint64_t shuffle_seed = 0);

/// The abstract move model under optimum_exact and the deadlock optimum
/// (stacking_deadlocks.h). A spot is (position, level); a block's start, goal and park locations
/// are spots (parks private, on the table), and the locations of one spot overlap each other.
struct SpotLayout {
  int n = 0;
  std::vector<int> start, goal, park;  // spot per block and role
  std::vector<int> above, below;       // per spot, -1 none
  std::vector<int> level;
  std::vector<int> goal_below;  // block under b in the goal, -1 on the table
  /// Spot of block b in role 0 (start), 1 (goal) or 2 (park).
  int spot(int b, int role) const { return role == 0 ? start[b] : role == 1 ? goal[b] : park[b]; }
};

SpotLayout spot_layout(const StackingInstance& inst);

/// The domain's rules for one pick-up and put-down: block b, now at spot `from`, is clear
/// (nothing on the spot above), spot `to` holds no other block, and `to` is on the table or on
/// a spot holding a block other than b. `occupant[spot]` is the block there, -1 none.
bool move_allowed(const SpotLayout& l, const std::vector<int>& occupant, int b, int from, int to);

/// Minimum number of pick-ups, by breadth-first search over the abstract moves (each block at
/// its start, goal or park location; the domain's free-space and support rules). -1 when
/// n > max_n.
int optimum_exact(const StackingInstance& inst, int max_n = 11);

/// n + the number of vertex-disjoint cycles (found greedily) in the precedence graph of the
/// "every block moves once, straight to its goal" schedule: each such cycle forces one block to
/// move twice, so this never exceeds the optimum.
int lower_bound(const StackingInstance& inst);

}  // namespace kvp::bench
