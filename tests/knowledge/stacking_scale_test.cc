// The planner at scale (issue 15): plans that do not depend on object names or line order,
// plateau-escaping macros that cut the search without changing the plan, and 100-block stacks
// solved and validated. The problems come from the benchmark's generator
// (tests/bench/knowledge/stacking_families.h, the same text deploy/domains/generate.py writes).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "stacking_families.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

struct Outcome {
  PlanStatus status = PlanStatus::kUnsolvable;
  long steps = -1;
  int pickups = -1;
  long expanded = 0;
  long evaluated = 0;
};

Outcome solve(const std::string& problem, bool macros = true, bool structural_ties = false,
              bool role_ties = true) {
  auto dom = testing::read_text_file(testing::domains_dir() + "/mobile_manipulation.kvp");
  EXPECT_TRUE(dom);
  auto c = testing::compile_text(*dom, problem);
  PlannerOptions opt;
  opt.time_limit_s = 120;  // a limit hit is a failure of the guidance, not of the machine
  opt.macros = macros;
  opt.structural_ties = structural_ties;
  opt.goal_role_ties = role_ties;
  PlanResult r = testing::plan_and_validate(c, opt);
  Outcome o;
  o.status = r.status;
  o.expanded = r.stats.expanded;
  o.evaluated = r.stats.evaluated;
  if (r.status == PlanStatus::kSolved) {
    o.steps = r.stats.plan_steps;
    o.pickups = testing::count_steps_named(c.task, r.plan, "pickUp");
  }
  return o;
}

// Block names permuted by a seeded shuffle; object list, init lines and goal conjuncts
// shuffled.
std::string permuted_text(const bench::StackingInstance& inst, std::mt19937_64& rng) {
  std::vector<int> perm(inst.n);
  for (int i = 0; i < inst.n; ++i) perm[i] = i + 1;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::string> names;
  for (int i = 0; i < inst.n; ++i) names.push_back(fmt::format("b{}", perm[i]));
  return bench::problem_text(inst, names, rng() | 1);
}

// The structured families: the optimal number of pick-ups whatever the names and the order of
// the lines, and plans of the same length up to a few moveCloseTo/perceive steps (measured:
// transfer and transfer-reversed identical, seed +-1 step, reverse n=19 228 against 233).
// Random stacks may differ by a pick-up either way; StackingRandom.* bounds them by 1.25x.
TEST(StackingScale, PermutedNamesGivePlansOfTheSameLength) {
  std::mt19937_64 rng(20261217);
  for (const char* family : {"seed", "reverse", "transfer", "transfer-reversed"})
    for (int n : {7, 12, 19}) {
      auto inst = bench::make_family(family, n, 1);
      Outcome base = solve(bench::problem_text(inst));
      ASSERT_EQ(base.status, PlanStatus::kSolved) << family << " n=" << n;
      EXPECT_EQ(base.pickups, inst.known_optimum) << family << " n=" << n;
      for (int k = 0; k < 3; ++k) {
        Outcome p = solve(permuted_text(inst, rng));
        SCOPED_TRACE(fmt::format("{} n={} permutation {}", family, n, k));
        ASSERT_EQ(p.status, PlanStatus::kSolved);
        EXPECT_EQ(p.pickups, base.pickups);
        EXPECT_LE(100 * std::abs(p.steps - base.steps), 3 * base.steps)
            << p.steps << " steps against " << base.steps;
      }
    }
}

// With structural tie-breaking the search itself is the same for a problem and any renaming
// of its objects and reordering of its lines: same expansions, evaluations, plan length and
// pick-ups, random stacks included.
TEST(StackingScale, StructuralTiesMakeTheSearchIndependentOfNamesAndLines) {
  std::mt19937_64 rng(4711);
  for (const char* family : {"seed", "reverse", "transfer", "random"})
    for (int n : {6, 9, 13})
      for (uint64_t seed : {1, 2}) {
        if (std::string(family) != "random" && seed > 1) continue;
        auto inst = bench::make_family(family, n, seed);
        Outcome base = solve(bench::problem_text(inst), true, true);
        ASSERT_EQ(base.status, PlanStatus::kSolved) << family << " n=" << n;
        for (int k = 0; k < 2; ++k) {
          Outcome p = solve(permuted_text(inst, rng), true, true);
          SCOPED_TRACE(fmt::format("{} n={} seed={} permutation {}", family, n, seed, k));
          ASSERT_EQ(p.status, PlanStatus::kSolved);
          EXPECT_EQ(p.expanded, base.expanded);
          EXPECT_EQ(p.evaluated, base.evaluated);
          EXPECT_EQ(p.steps, base.steps);
          EXPECT_EQ(p.pickups, base.pickups);
        }
      }
}

// With the planner's default options the search on seeded random stacks is the same for any
// renaming and reordering: same expansions, evaluations, steps and pick-ups. (With ids within
// a role, structural_ties off, the same permutations took up to 1.58x the expansions.)
TEST(StackingScale, DefaultOptionsSearchRandomStacksTheSameUnderRenaming) {
  std::mt19937_64 rng(20261217);
  const PlannerOptions defaults;
  for (int n : {8, 12, 16})
    for (uint64_t seed : {1, 2, 3, 4}) {
      auto inst = bench::make_family("random", n, seed);
      Outcome base = solve(bench::problem_text(inst), defaults.macros, defaults.structural_ties,
                           defaults.goal_role_ties);
      ASSERT_EQ(base.status, PlanStatus::kSolved) << "n=" << n << " seed=" << seed;
      Outcome p = solve(permuted_text(inst, rng), defaults.macros, defaults.structural_ties,
                        defaults.goal_role_ties);
      SCOPED_TRACE(
          fmt::format("n={} seed={}: {} against {} expanded", n, seed, p.expanded, base.expanded));
      ASSERT_EQ(p.status, PlanStatus::kSolved);
      EXPECT_EQ(p.expanded, base.expanded);
      EXPECT_EQ(p.evaluated, base.evaluated);
      EXPECT_EQ(p.steps, base.steps);
      EXPECT_EQ(p.pickups, base.pickups);
    }
}

// With the default tie order (goal roles, then ids) a renamed and reordered random stack is
// searched about as the original: at most 1.5x its expansions (plus a few for tiny searches)
// and about as many pick-ups. With ids alone the permuted searches took 4-9x the expansions
// at these sizes (tests/bench/README.md, knowledge, "Issue 15, fourth pass"): hill-climbing
// put lifted blocks back on their start places, which had the lower ids after shuffling.
TEST(StackingScale, PermutedRandomStacksSearchLikeTheOriginal) {
  std::mt19937_64 rng(1517);
  for (int n : {10, 14, 18})
    for (uint64_t seed : {1, 2, 3}) {
      auto inst = bench::make_family("random", n, seed);
      Outcome base = solve(bench::problem_text(inst));
      ASSERT_EQ(base.status, PlanStatus::kSolved) << "n=" << n << " seed=" << seed;
      for (int k = 0; k < 2; ++k) {
        Outcome p = solve(permuted_text(inst, rng));
        SCOPED_TRACE(fmt::format("n={} seed={} permutation {}: {} against {} expanded", n, seed, k,
                                 p.expanded, base.expanded));
        ASSERT_EQ(p.status, PlanStatus::kSolved);
        EXPECT_LE(2 * p.expanded, 3 * base.expanded + 60);
        EXPECT_GE(p.pickups, bench::lower_bound(inst));
        EXPECT_LE(p.pickups, base.pickups + 2);
      }
    }
}

// The macros replace the plateau searches of the stack-clearing tier: the same plan with a
// fraction of the heuristic evaluations (n=30: 686 against 4851 at the time of writing).
TEST(StackingScale, MacrosCutEvaluationsWithoutChangingThePlan) {
  for (const char* family : {"seed", "reverse", "transfer"}) {
    auto inst = bench::make_family(family, 30, 1);
    const std::string text = bench::problem_text(inst);
    Outcome with = solve(text, true);
    Outcome without = solve(text, false);
    SCOPED_TRACE(family);
    ASSERT_EQ(with.status, PlanStatus::kSolved);
    ASSERT_EQ(without.status, PlanStatus::kSolved);
    EXPECT_EQ(with.steps, without.steps);
    EXPECT_EQ(with.pickups, without.pickups);
    EXPECT_LT(3 * with.evaluated, without.evaluated);
  }
}

// generate.py stacking 100 (the seed family): solved, every step validated, the optimal
// 2n - 1 pick-ups and the 12n - 5 steps of the smaller instances; also a seeded random
// rearrangement of 100 blocks solved and validated (about 1 s of search), and the same
// rearrangement renamed and reordered within 1.5x of the original's expansions (with ties by
// id alone a permuted form of it took 82 s, 96071 expansions; tests/bench/README.md,
// knowledge, "Issue 15, third pass" and "fourth pass").
TEST(StackingScaleSlow, HundredBlocksSolvedAndValidated) {
  auto seed = bench::make_family("seed", 100, 1);
  Outcome o = solve(bench::problem_text(seed));
  ASSERT_EQ(o.status, PlanStatus::kSolved);
  EXPECT_EQ(o.pickups, 199);
  EXPECT_EQ(o.steps, 12 * 100 - 5);
  auto random = bench::make_family("random", 100, 1);
  Outcome r = solve(bench::problem_text(random));
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_GE(r.pickups, bench::lower_bound(random));
  std::mt19937_64 rng(100);
  Outcome p = solve(permuted_text(random, rng));
  ASSERT_EQ(p.status, PlanStatus::kSolved);
  EXPECT_GE(p.pickups, bench::lower_bound(random));
  EXPECT_LE(2 * p.expanded, 3 * r.expanded) << p.expanded << " against " << r.expanded;
}

}  // namespace
}  // namespace kvp::knowledge
