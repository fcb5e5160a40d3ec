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

// FORCE SENSING replanned with c1 already in the hand: the empty hand must come before c2's
// placement, and putting c1 on the target achieves both c1's goal and the empty hand, so c1's
// goal stays in the empty hand's tier instead of waiting for the last one (a first tier of the
// empty hand alone puts c1 down anywhere and grasps it again).
TEST(GoalAgenda, LatestTiersKeepAGoalWithTheEarlierGoalItsAchieverAlsoReaches) {
  auto c = testing::compile_deploy("force_sensing.kvp", "problems/force-02.kvp");
  const Task& task = c.task;
  ActionId grasp = -1;
  for (ActionId a = 0; a < static_cast<ActionId>(task.actions().size()); ++a)
    if (task.action_name(a) == "grasp(c1, source)") grasp = a;
  ASSERT_GE(grasp, 0);
  SymbolicOracle oracle(c.oracle);
  ExternCache ext(task, oracle);
  ASSERT_TRUE(applicable(task, grasp, task.initial_state(), &ext));
  const KnowledgeState holding = apply(task, grasp, task.initial_state(), &ext);
  RelaxedTask relaxed(task);
  const auto late = goal_agenda(relaxed, holding, true);
  ASSERT_EQ(task.goal().size(), 3u);  // on(c1, target), on(c2, target), handEmpty
  ASSERT_GE(late.size(), 2u);
  const auto t = tier_of(late, 3);
  EXPECT_LT(t[2], t[1]);  // the empty hand before c2 is grasped and placed
  EXPECT_EQ(t[0], t[2]);  // c1 placed with it
}

}  // namespace
}  // namespace kvp::knowledge
