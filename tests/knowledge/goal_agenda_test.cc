// Goal agenda tiers (knowledge/goal_agenda.h), earliest and latest, on seeded random stack
// rearrangements (the benchmark's generator): the same tiers and orders, only the goals that
// nothing must follow move, and they move to the last tier (the top block of every goal stack,
// the empty hand).
#include <gtest/gtest.h>

#include <algorithm>

#include "knowledge/goal_agenda.h"
#include "stacking_families.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

std::vector<int> tier_of(const std::vector<std::vector<int>>& tiers, size_t goals) {
  std::vector<int> t(goals, -1);
  for (size_t k = 0; k < tiers.size(); ++k)
    for (int g : tiers[k]) {
      EXPECT_EQ(t[g], -1) << "goal " << g << " in two tiers";
      t[g] = static_cast<int>(k);
    }
  for (size_t g = 0; g < goals; ++g) EXPECT_GE(t[g], 0) << "goal " << g << " in no tier";
  return t;
}

TEST(GoalAgenda, LatestTiersPutTheTopOfEveryGoalStackLast) {
  auto dom = testing::read_text_file(testing::domains_dir() + "/mobile_manipulation.kvp");
  ASSERT_TRUE(dom);
  int moved = 0;
  for (int n = 6; n <= 12; ++n)
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      SCOPED_TRACE(fmt::format("random n={} seed={}", n, seed));
      const auto inst = bench::make_family("random", n, seed);
      auto c = testing::compile_text(*dom, bench::problem_text(inst));
      RelaxedTask relaxed(c.task);
      const auto early = goal_agenda(relaxed, c.task.initial_state(), false);
      const auto late = goal_agenda(relaxed, c.task.initial_state(), true);
      const size_t ng = c.task.goal().size();
      // One location goal per block, in block order, then K(handEmpty).
      ASSERT_EQ(ng, static_cast<size_t>(n) + 1);
      ASSERT_EQ(late.size(), early.size());
      const auto te = tier_of(early, ng), tl = tier_of(late, ng);
      const int last = static_cast<int>(late.size()) - 1;
      for (const auto& [pos, blocks] : inst.goal) {
        // Each block rests on the one before it: never a later tier than the block above.
        for (size_t k = 0; k + 1 < blocks.size(); ++k) {
          EXPECT_LT(te[blocks[k]], te[blocks[k + 1]]);
          EXPECT_LT(tl[blocks[k]], tl[blocks[k + 1]]);
        }
        EXPECT_EQ(tl[blocks.back()], last) << "top of the goal stack at " << pos;
      }
      EXPECT_EQ(tl[n], last) << "the empty hand";
      for (size_t g = 0; g < ng; ++g) {
        EXPECT_GE(tl[g], te[g]);
        moved += tl[g] != te[g];
      }
    }
  EXPECT_GT(moved, 0);  // the two orders differ somewhere, else this tests nothing
}

}  // namespace
}  // namespace kvp::knowledge
