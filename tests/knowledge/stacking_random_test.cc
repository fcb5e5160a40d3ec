// Stack rearrangements the planner has no built-in order for: seeded random initial and goal
// stacks (tests/bench/knowledge/stacking_families.h, the benchmark's own generator) and a
// stack reversed in place, each solved and validated with the pick-ups within 1.25x of the
// optimum (exhaustive search over the abstract block moves up to 12 blocks, the deadlock
// optimum at 20 and 30), also with the block names permuted and every list of the problem
// shuffled.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "stacking_deadlocks.h"
#include "stacking_families.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

int pickups(const CompiledProblem& c, const PlanTree& plan) {
  return testing::count_steps_named(c.task, plan, "pickUp");
}

struct Outcome {
  PlanStatus status;
  int pickups;
};

Outcome solve(const std::string& problem) {
  auto dom = testing::read_text_file(testing::domains_dir() + "/mobile_manipulation.kvp");
  EXPECT_TRUE(dom);
  auto c = testing::compile_text(*dom, problem);
  PlannerOptions opt;
  // Generous: these plan in well under a second (tests/bench/README.md); a limit hit is a
  // failure of the search guidance, not of the machine.
  opt.time_limit_s = 60;
  PlanResult r = testing::plan_and_validate(c, opt);
  EXPECT_EQ(r.plan.tree_size().stored_branches, 0);
  return {r.status, r.status == PlanStatus::kSolved ? pickups(c, r.plan) : -1};
}

// Names b1..bn permuted by a seeded shuffle, and the object list, init lines and goal
// conjuncts shuffled: the search must not lean on names or line order.
std::string permuted_text(const bench::StackingInstance& inst, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> perm(inst.n);
  for (int i = 0; i < inst.n; ++i) perm[i] = i + 1;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::string> names;
  for (int i = 0; i < inst.n; ++i) names.push_back(fmt::format("b{}", perm[i]));
  return bench::problem_text(inst, names, rng() | 1);
}

// `best`: the optimum, by default from exhaustive search (n <= 12).
void expect_near_optimal(const bench::StackingInstance& inst, uint64_t seed, int best = -1) {
  if (best < 0) best = bench::optimum_exact(inst, 12);
  ASSERT_GT(best, 0);
  for (bool permute : {false, true}) {
    SCOPED_TRACE(fmt::format("{} n={} seed={} permuted={} optimum={}", inst.family, inst.n, seed,
                             permute, best));
    Outcome o = solve(permute ? permuted_text(inst, seed * 7919 + static_cast<uint64_t>(inst.n))
                              : bench::problem_text(inst));
    ASSERT_EQ(o.status, PlanStatus::kSolved);
    EXPECT_GE(o.pickups, best);  // the optimum is a true lower bound on every valid plan
    EXPECT_LE(4 * o.pickups, 5 * best);
  }
}

// With the earliest goal tiers (PlannerOptions::latest_goal_tiers off) four of these 70 were
// over 1.25x (n = 7 seed 1: 13 pick-ups, optimum 9; n = 12 seed 4: 23, optimum 18).
TEST(StackingRandom, SeededRandomStacksWithinQuarterOfOptimum) {
  for (int n = 6; n <= 12; ++n)
    for (uint64_t seed = 1; seed <= 10; ++seed)
      expect_near_optimal(bench::make_family("random", n, seed), seed);
}

// The size, against the exact optimum from the stacks' deadlocks
// (tests/bench/knowledge/stacking_deadlocks.h; before it only a lower bound was known here and
// the ratio against it read 1.4-1.6).
TEST(StackingRandom, TwentyAndThirtyBlocksWithinQuarterOfExactOptimum) {
  for (int n : {20, 30})
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      const bench::StackingInstance inst = bench::make_family("random", n, seed);
      const bench::DeadlockOptimum d = bench::optimum_by_deadlocks(inst);
      ASSERT_TRUE(d.complete);
      expect_near_optimal(inst, seed, d.optimum);
    }
}

// The shape where landmarks order only the middle block (even n); the goal-consistent orders
// give the rest. Optimal is 2n (every block moved away once and back once).
TEST(StackingRandom, ReversedStackInPlace) {
  for (int n = 8; n <= 12; ++n) expect_near_optimal(bench::make_family("reverse", n, 1), 1);
}

}  // namespace
}  // namespace kvp::knowledge
