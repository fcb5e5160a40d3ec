// Lasting goals searched one at a time (PlannerOptions::lasting_goals_one_by_one) and the
// searches of the earlier tiers narrowed to what their goals depend on
// (PlannerOptions::tier_relevance); knowledge/planner_stages.cc.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "knowledge/extern_oracle.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/planner.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;

std::string colorballs(const std::string& instance, const std::string& file) {
  return std::string(KVP_SHARED_DATA) + "/contingent-clg/colorballs/colorballs-" + instance + "/" +
         file;
}

kn::PlanResult plan(const Translation& t, bool one_by_one, bool relevance, long node_limit) {
  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::PlannerOptions popt;
  popt.time_limit_s = 60;
  popt.node_limit = node_limit;
  popt.lasting_goals_one_by_one = one_by_one;
  popt.tier_relevance = relevance;
  return kn::plan(t.task, oracle, popt);
}

// Once lit, a lamp stays lit: three goals, three tiers. The agenda alone finds no order
// between them (one tier).
TEST(LastingGoals, GoalsNoStepUndoesGetATierEach) {
  const Translation t =
      test::translate_files(test::data("lamps_domain.pddl"), test::data("lamps_problem.pddl"));
  const kn::PlanResult with = plan(t, true, true, 1'000'000);
  ASSERT_EQ(with.status, kn::PlanStatus::kSolved) << with.reason;
  EXPECT_EQ(with.stats.goal_tiers, static_cast<int>(t.task.goal().size()));
  const kn::PlanResult without = plan(t, false, true, 1'000'000);
  ASSERT_EQ(without.status, kn::PlanStatus::kSolved) << without.reason;
  EXPECT_LT(without.stats.goal_tiers, with.stats.goal_tiers);
}

// With a step that turns a lamp off the goals are not lasting: the agenda's tiers stay.
TEST(LastingGoals, GoalsAStepCanUndoKeepTheAgendasTiers) {
  const Translation t =
      test::translate_files(test::data("lamps_off_domain.pddl"), test::data("lamps_problem.pddl"));
  const kn::PlanResult with = plan(t, true, true, 1'000'000);
  ASSERT_EQ(with.status, kn::PlanStatus::kSolved) << with.reason;
  const kn::PlanResult without = plan(t, false, true, 1'000'000);
  ASSERT_EQ(without.status, kn::PlanStatus::kSolved) << without.reason;
  EXPECT_EQ(with.stats.goal_tiers, without.stats.goal_tiers);
  EXPECT_LT(with.stats.goal_tiers, static_cast<int>(t.task.goal().size()));
}

// One ball at a time, each search sensing only where its own ball is: colorballs-04-3 is
// solved within 50000 generated states. Without the narrowing, a search for one ball that
// leaves hill-climbing branches on where the other balls are, and best-first search wades
// through every combination of those outcomes (over 250000 expansions at 10 s).
TEST(LastingGoals, ColorballsSearchesSenseOnlyTheirOwnBall) {
  if (!std::filesystem::exists(colorballs("04-3", "p.pddl"))) GTEST_SKIP() << "no CLG suite";
  const Translation t =
      test::translate_files(colorballs("04-3", "d.pddl"), colorballs("04-3", "p.pddl"));
  const kn::PlanResult with = plan(t, true, true, 50'000);
  ASSERT_EQ(with.status, kn::PlanStatus::kSolved) << with.reason;
  EXPECT_EQ(with.stats.goal_tiers, 3);
  const kn::PlanResult without = plan(t, true, false, 50'000);
  EXPECT_EQ(without.status, kn::PlanStatus::kLimitReached) << without.reason;
}

// The plans stay valid: every reused stage works from the bin cell it is reused at
// (colorballs-03-4, 22000 sampled initial states, and every state of 03-2).
TEST(LastingGoals, ColorballsPlansOneBallAtATimeAreValid) {
  for (const std::string instance : {"03-2", "03-4"}) {
    if (!std::filesystem::exists(colorballs(instance, "p.pddl"))) GTEST_SKIP() << "no CLG suite";
    PddlSolveOptions opt;
    opt.time_limit_s = 60;
    auto s = solve_pddl(colorballs(instance, "d.pddl"), colorballs(instance, "p.pddl"), opt);
    ASSERT_TRUE(s.has_value()) << s.error().to_string();
    ASSERT_EQ(s->status, PddlStatus::kSolved) << instance << ": " << s->reason;
    ASSERT_TRUE(s->validation.has_value());
    EXPECT_TRUE(s->validation->valid) << instance;
    EXPECT_GT(s->reused, 0) << instance;
  }
}

}  // namespace
}  // namespace kvp::pddl
