// Enumeration and sampling of the initial states consistent with :init.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/initial_states.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

using test::data;
using test::ground_files;

bool consistent(const GroundTask& t, const State& s) {
  for (int a : t.init_true) {
    if (!s[static_cast<std::size_t>(a)]) return false;
  }
  for (const auto& o : t.oneof) {
    int n = 0;
    for (const GroundLiteral& l : o) n += s[static_cast<std::size_t>(l.atom)] == l.positive;
    if (n != 1) return false;
  }
  for (const auto& c : t.clauses) {
    int n = 0;
    for (const GroundLiteral& l : c) n += s[static_cast<std::size_t>(l.atom)] == l.positive;
    if (n == 0) return false;
  }
  return true;
}

TEST(InitialStatesTest, OneofGivesOneStatePerMember) {
  const GroundTask t = ground_files("bombs_domain.pddl", "bombs_problem.pddl");
  InitialStates states(t);
  std::set<State> seen;
  const auto outcome = states.enumerate(100, [&](const State& s) {
    EXPECT_TRUE(consistent(t, s));
    seen.insert(s);
    return true;
  });
  EXPECT_TRUE(outcome.complete);
  EXPECT_EQ(outcome.visited, 3u);
  EXPECT_EQ(seen.size(), 3u);
}

TEST(InitialStatesTest, ClausesAndFreeUnknowns) {
  // (or a b), (or (not a) (not b)), c unknown: a xor b, times c free = 4 states.
  const GroundTask t = ground_files("trap_domain.pddl", "clauses_problem.pddl");
  InitialStates states(t);
  std::set<State> seen;
  states.enumerate(100, [&](const State& s) {
    EXPECT_TRUE(consistent(t, s));
    seen.insert(s);
    return true;
  });
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_EQ(states.count(100), 4u);
  const auto cut = states.enumerate(3, [](const State&) { return true; });
  EXPECT_EQ(cut.visited, 3u);
  EXPECT_FALSE(cut.complete);
  const auto exact = states.enumerate(4, [](const State&) { return true; });
  EXPECT_TRUE(exact.complete);
}

TEST(InitialStatesTest, SamplingIsSeededAndConsistent) {
  const GroundTask t = ground_files("trap_domain.pddl", "clauses_problem.pddl");
  InitialStates states(t);
  std::mt19937_64 a(7), b(7);
  std::set<State> seen;
  for (int i = 0; i < 64; ++i) {
    auto x = states.sample(a);
    auto y = states.sample(b);
    ASSERT_TRUE(x && y);
    EXPECT_EQ(*x, *y);
    EXPECT_TRUE(consistent(t, *x));
    seen.insert(*x);
  }
  EXPECT_EQ(seen.size(), 4u);  // 64 draws reach all 4 states
}

TEST(InitialStatesTest, InconsistentInitHasNoState) {
  const std::string d = "(define (domain d) (:predicates (p) (q)) (:action a :effect (p)))";
  const std::string p =
      "(define (problem x) (:domain d) (:init (oneof (p) (q)) (or (not (p))) (or (not (q))))"
      " (:goal (p)))";
  auto input = load_pddl_text(d, "d", p, "p");
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  InitialStates states(*t);
  EXPECT_EQ(states.count(10), 0u);
  std::mt19937_64 rng(1);
  EXPECT_FALSE(states.sample(rng).has_value());
}

}  // namespace
}  // namespace kvp::pddl
