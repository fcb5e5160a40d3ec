// The deadlock optimum of the stacking benchmark (tests/bench/knowledge/stacking_deadlocks.h)
// against exhaustive search on seeded random instances, and its schedules replayed under the
// abstract move rules: the bench's n = 20-30 optimum column rests on these.
#include "stacking_deadlocks.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "stacking_families.h"

namespace kvp::bench {
namespace {

TEST(StackingDeadlocks, OptimumEqualsExhaustiveSearchOnRandomStacks) {
  for (int n = 4; n <= 11; ++n)
    for (uint64_t seed = 1; seed <= 30; ++seed) {
      const StackingInstance inst = make_family("random", n, seed);
      SCOPED_TRACE(fmt::format("random n={} seed={}", n, seed));
      const int exact = optimum_exact(inst, 11);
      for (DeadlockMethod method : {DeadlockMethod::kCycles, DeadlockMethod::kOnceMoved}) {
        const DeadlockOptimum d = optimum_by_deadlocks(inst, 20'000, method);
        ASSERT_TRUE(d.complete);
        EXPECT_EQ(d.optimum, exact);
        EXPECT_EQ(d.lower, exact);
        EXPECT_EQ(static_cast<int>(d.parked.size()), exact - n);
        EXPECT_EQ(replay_moves(inst, d.moves), exact);
        EXPECT_LE(d.fvs_bound, exact);  // a feedback vertex set is only a lower bound here
        EXPECT_GE(d.fvs_bound, lower_bound(inst));
      }
    }
}

// The structured families' formulas (tests/bench/knowledge/stacking_families.cc) at sizes the
// exhaustive search does not reach.
TEST(StackingDeadlocks, OptimumMatchesTheStructuredFamiliesFormulas) {
  for (const char* family : {"seed", "reverse", "transfer", "transfer-reversed"})
    for (int n : {2, 5, 12, 30}) {
      const StackingInstance inst = make_family(family, n, 1);
      SCOPED_TRACE(fmt::format("{} n={}", family, n));
      const DeadlockOptimum d = optimum_by_deadlocks(inst);
      ASSERT_TRUE(d.complete);
      EXPECT_EQ(d.optimum, inst.known_optimum);
      EXPECT_EQ(replay_moves(inst, d.moves), inst.known_optimum);
    }
}

// The two searches agree beyond the exhaustive search's reach.
TEST(StackingDeadlocks, BothSearchesAgreeOnLargerRandomStacks) {
  for (int n : {16, 20, 30})
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const StackingInstance inst = make_family("random", n, seed);
      SCOPED_TRACE(fmt::format("random n={} seed={}", n, seed));
      const DeadlockOptimum a = optimum_by_deadlocks(inst, 20'000, DeadlockMethod::kCycles);
      const DeadlockOptimum b = optimum_by_deadlocks(inst, 20'000, DeadlockMethod::kOnceMoved);
      ASSERT_TRUE(a.complete && b.complete);
      EXPECT_EQ(a.optimum, b.optimum);
      EXPECT_EQ(replay_moves(inst, a.moves), a.optimum);
      EXPECT_EQ(replay_moves(inst, b.moves), b.optimum);
    }
}

// A schedule one move short of the optimum cannot be a plan, so the replay must reject every
// schedule with one move left out; and a schedule must not replay with two moves swapped
// where the second depends on the first.
TEST(StackingDeadlocks, ReplayRejectsSchedulesShorterThanTheOptimum) {
  int rejected_swaps = 0;
  for (int n = 4; n <= 20; n += 4)
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const StackingInstance inst = make_family("random", n, seed);
      SCOPED_TRACE(fmt::format("random n={} seed={}", n, seed));
      const DeadlockOptimum d = optimum_by_deadlocks(inst);
      ASSERT_EQ(replay_moves(inst, d.moves), d.optimum);
      for (size_t i = 0; i < d.moves.size(); ++i) {
        std::vector<BlockMove> shorter = d.moves;
        shorter.erase(shorter.begin() + static_cast<long>(i));
        EXPECT_EQ(replay_moves(inst, shorter), -1) << "without move " << i;
      }
      for (size_t i = 0; i + 1 < d.moves.size(); ++i) {
        std::vector<BlockMove> swapped = d.moves;
        std::swap(swapped[i], swapped[i + 1]);
        if (replay_moves(inst, swapped) == -1) ++rejected_swaps;
      }
    }
  EXPECT_GT(rejected_swaps, 0);  // the order matters somewhere: the replay checks it
}

}  // namespace
}  // namespace kvp::bench
