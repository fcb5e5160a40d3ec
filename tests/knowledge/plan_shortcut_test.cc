// Window shortcuts (knowledge/plan_shortcut.h): a detour that action elimination cannot remove
// is reordered, the state after it is unchanged, and with structural ties the stacking plans
// keep their 12n - 5 steps.
#include <gtest/gtest.h>

#include <map>

#include "knowledge/plan_shortcut.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

ActionId find_action(const Task& task, const std::string& name) {
  for (ActionId a = 0; a < static_cast<ActionId>(task.actions().size()); ++a)
    if (task.action_name(a) == name) return a;
  ADD_FAILURE() << "no action " << name;
  return -1;
}

// The detour structural ties made at the start of stacking-06: perceive b6, go to b1 to
// perceive it, come back to pick b6 up. No single step can be dropped (the perception of b6
// is needed, and dropping the first move disables it), but perceiving b1 first saves a move.
TEST(PlanShortcut, ADetourToPerceiveASecondBlockIsReordered) {
  auto c = testing::compile_deploy("mobile_manipulation.kvp", "problems/stacking-06.kvp");
  const Task& task = c.task;
  std::vector<ActionId> detour;
  for (const char* a : {"moveCloseTo(s_b6)", "perceive(b6, s_b6)", "moveCloseTo(s_b1)",
                        "perceive(b1, s_b1)", "moveCloseTo(s_b6)", "pickUp(b6, s_b6)"})
    detour.push_back(find_action(task, a));
  SymbolicOracle oracle(c.oracle);
  ExternCache ext(task, oracle);
  KnowledgeState end = task.initial_state();
  for (ActionId a : detour) {
    ASSERT_TRUE(applicable(task, a, end, &ext)) << task.action_name(a);
    end = apply(task, a, end, &ext);
  }
  ShortcutStats stats;
  auto out = shortcut_windows(task, task.initial_state(), detour, &ext, 6, {}, &stats);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(stats.steps_saved, 1);
  KnowledgeState s = task.initial_state();
  for (ActionId a : out) {
    ASSERT_TRUE(applicable(task, a, s, &ext)) << task.action_name(a);
    s = apply(task, a, s, &ext);
  }
  EXPECT_TRUE(s == end);
  // The same actions: only the order changed and one move went.
  std::map<ActionId, int> before, after;
  for (ActionId a : detour) ++before[a];
  for (ActionId a : out) ++after[a];
  EXPECT_EQ(after[find_action(task, "moveCloseTo(s_b6)")], 1);
  EXPECT_EQ(after.size(), before.size());
  // A window shorter than the detour leaves the sequence as it is.
  EXPECT_EQ(shortcut_windows(task, task.initial_state(), detour, &ext, 4, {}).size(), 6u);
}

// A sequence with nothing to shorten comes back unchanged.
TEST(PlanShortcut, AnOptimalSequenceIsLeftAsItIs) {
  auto c = testing::compile_deploy("mobile_manipulation.kvp", "problems/stacking-01.kvp");
  PlanResult r = testing::plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  SymbolicOracle oracle(c.oracle);
  ExternCache ext(c.task, oracle);
  auto path = r.plan.first_path();
  EXPECT_EQ(shortcut_windows(c.task, c.task.initial_state(), path, &ext, 8, {}), path);
}

// With the default options (structural ties on) the seed paper's stacking task keeps its
// 12n - 5 steps; without the shortcuts n = 6, 7 and 10 took one step more.
TEST(PlanShortcut, StackingKeepsTwelveNMinusFiveStepsWithStructuralTies) {
  for (int n : {6, 7, 10}) {
    auto c = testing::compile_deploy("mobile_manipulation.kvp",
                                     fmt::format("problems/stacking-{:02d}.kvp", n));
    PlannerOptions opt;
    opt.structural_ties = true;
    PlanResult r = testing::plan_and_validate(c, opt);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << "n=" << n;
    EXPECT_EQ(r.stats.plan_steps, 12 * n - 5) << "n=" << n;
    EXPECT_EQ(testing::count_steps_named(c.task, r.plan, "pickUp"), 2 * n - 1) << "n=" << n;
  }
}

}  // namespace
}  // namespace kvp::knowledge
