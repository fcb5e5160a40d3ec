// Goal-role tie ranks (knowledge/role_ranks.h): the roles come from the goal and the initial
// fluents, never from names or line order, and rank moves towards goal places before free
// places before start places.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "knowledge/relaxation.h"
#include "knowledge/role_ranks.h"
#include "stacking_families.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

CompiledProblem compile_instance(const bench::StackingInstance& inst, uint64_t permutation) {
  auto dom = testing::read_text_file(testing::domains_dir() + "/mobile_manipulation.kvp");
  EXPECT_TRUE(dom);
  if (permutation == 0) return testing::compile_text(*dom, bench::problem_text(inst));
  std::mt19937_64 rng(permutation);
  std::vector<int> perm(inst.n);
  for (int i = 0; i < inst.n; ++i) perm[i] = i + 1;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::string> names;
  for (int i = 0; i < inst.n; ++i) names.push_back(fmt::format("b{}", perm[i]));
  return testing::compile_text(*dom, bench::problem_text(inst, names, rng() | 1));
}

// The generator's places: g_<block> (goal), p_<block> (parking), s_<block> (start), home
// (where the robot starts).
int expected_role(const std::string& name) {
  if (name == "home" || name.starts_with("s_")) return 2;
  if (name.starts_with("p_")) return 1;
  return 0;  // blocks and goal places
}

TEST(RoleRanks, ObjectRolesComeFromTheGoalAndTheInitialFluents) {
  for (uint64_t seed : {1, 2, 3})
    for (uint64_t permutation : {0, 11, 12}) {
      auto c = compile_instance(bench::make_family("random", 9, seed), permutation);
      auto roles = object_roles(c.task);
      ASSERT_EQ(roles.size(), c.task.objects().size());
      std::map<int, int> count;
      for (size_t o = 0; o < roles.size(); ++o) {
        const std::string& name = c.task.objects()[o].name;
        EXPECT_EQ(roles[o], expected_role(name)) << name;
        ++count[roles[o]];
      }
      // 9 blocks + 9 goal places; 9 parking places; 9 start places + home.
      EXPECT_EQ(count[0], 18);
      EXPECT_EQ(count[1], 9);
      EXPECT_EQ(count[2], 10);
    }
}

// Every moveCloseTo towards a goal place ranks before every one towards a parking place, and
// those before the ones towards start places, whatever the names and the line order; within a
// role the base order (ids) decides.
TEST(RoleRanks, MovesTowardsGoalPlacesFirstThenFreeThenStart) {
  for (uint64_t permutation : {0, 5, 6, 7}) {
    auto c = compile_instance(bench::make_family("random", 8, 2), permutation);
    RelaxedTask relaxed(c.task);
    TieRanks ranks = goal_role_ranks(relaxed, nullptr);
    ASSERT_EQ(ranks.action.size(), c.task.actions().size());
    std::map<int, std::pair<int, int>> range;  // role -> (min rank, max rank)
    int moves = 0;
    for (size_t a = 0; a < c.task.actions().size(); ++a) {
      const auto& act = c.task.actions()[a];
      if (act.name != "moveCloseTo") continue;
      ++moves;
      int role = expected_role(c.task.objects()[act.args[0]].name);
      auto [it, fresh] = range.emplace(role, std::pair{ranks.action[a], ranks.action[a]});
      it->second.first = std::min(it->second.first, ranks.action[a]);
      it->second.second = std::max(it->second.second, ranks.action[a]);
    }
    SCOPED_TRACE(fmt::format("permutation {}", permutation));
    ASSERT_GT(moves, 0);
    ASSERT_EQ(range.size(), 3u);
    EXPECT_LT(range[0].second, range[1].first);
    EXPECT_LT(range[1].second, range[2].first);
    // Ranks are permutations.
    std::vector<int> sorted = ranks.action;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], static_cast<int>(i));
    sorted = ranks.fact;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], static_cast<int>(i));
  }
}

}  // namespace
}  // namespace kvp::knowledge
