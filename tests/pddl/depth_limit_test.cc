// Deeply nested input must be rejected with a located "nesting too deep" error, never a stack
// overflow; input just inside the bound must still load, ground and translate (the later
// recursive walks over formulas see the same depth). Nestings are generated from a seed.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/parser.h"
#include "knowledge/pddl/translate.h"

namespace kvp::pddl {
namespace {

// Where a nested construct is placed.
enum class Place { kPrecondition, kEffect, kGoal, kInit };

struct Nested {
  std::string domain, problem;
};

// `depth` nested operators around a leaf, with operators drawn from `rng`; formulas mix
// and / not / or / imply, effects and / when, :init elements and. `not` always wraps exactly
// one child, so only the depth can make the file invalid. Deep `not` chains keep an even
// count of negations on the way to (p) so the formula is satisfiable when it is a
// precondition or goal that must be reached.
std::string nest(Place place, int depth, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, 3);
  std::string open, close;
  if (place == Place::kEffect) {
    for (int i = 0; i < depth; ++i) {
      if (pick(rng) % 2 == 0) {
        open += "(and ";
      } else {
        open += "(when (q) ";
      }
      close += ")";
    }
    return open + "(p)" + close;
  }
  if (place == Place::kInit) {
    for (int i = 0; i < depth; ++i) {
      open += "(and ";
      close += ")";
    }
    return open + "(q)" + close;
  }
  int negations = 0;
  for (int i = 0; i < depth; ++i) {
    const int op = pick(rng);
    if (op == 0) open += "(and ";
    if (op == 1) {
      open += "(not ";
      ++negations;
    }
    if (op == 2) open += "(or ";
    if (op == 3) open += "(imply (q) ";
    close += ")";
    // Separate lines now and then, so the expected location is not always on line 1.
    if (pick(rng) == 0) open += "\n";
  }
  const std::string leaf = negations % 2 == 0 ? "(p)" : "(not (p))";
  return open + leaf + close;
}

Nested make(Place place, int depth, std::mt19937_64& rng) {
  const std::string formula = nest(place, depth, rng);
  const bool pre = place == Place::kPrecondition;
  const bool eff = place == Place::kEffect;
  Nested n;
  n.domain = "(define (domain deep)\n(:predicates (p) (q))\n(:action a\n:precondition " +
             (pre ? formula : std::string("(q)")) + "\n:effect " +
             (eff ? formula : std::string("(p)")) + "))\n";
  n.problem = "(define (problem deep-1) (:domain deep)\n(:init " +
              (place == Place::kInit ? formula : std::string("(q)")) + ")\n(:goal " +
              (place == Place::kGoal ? formula : std::string("(p)")) + "))\n";
  return n;
}

// Line and column of the first '(' opened while kMaxParseDepth are already open.
Location first_too_deep(const std::string& text) {
  std::size_t depth = 0;
  int line = 1, column = 1;
  for (char c : text) {
    if (c == '(') {
      if (depth == kMaxParseDepth) return {line, column};
      ++depth;
    } else if (c == ')') {
      --depth;
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {};
}

constexpr Place kPlaces[] = {Place::kPrecondition, Place::kEffect, Place::kGoal, Place::kInit};

TEST(DepthLimitTest, TooDeepIsALocatedErrorInEveryPlace) {
  std::mt19937_64 rng(16);
  std::uniform_int_distribution<int> depth_of(static_cast<int>(kMaxParseDepth), 20000);
  for (int round = 0; round < 40; ++round) {
    const Place place = kPlaces[round % 4];
    const Nested n = make(place, depth_of(rng), rng);
    auto input = load_pddl_text(n.domain, "d.pddl", n.problem, "p.pddl");
    ASSERT_FALSE(input.has_value()) << "round " << round;
    const bool in_domain = place == Place::kPrecondition || place == Place::kEffect;
    const Location expected = first_too_deep(in_domain ? n.domain : n.problem);
    EXPECT_EQ(input.error().file, in_domain ? "d.pddl" : "p.pddl");
    EXPECT_EQ(input.error().where.line, expected.line) << input.error().to_string();
    EXPECT_EQ(input.error().where.column, expected.column) << input.error().to_string();
    EXPECT_NE(input.error().message.find("nesting too deep"), std::string::npos)
        << input.error().to_string();
  }
}

// The file: 14000 nested (and (not (or ... , about 100 kB, used to overflow the stack.
TEST(DepthLimitTest, FourteenThousandLevelsAreRejected) {
  std::string goal;
  const char* ops[] = {"(and ", "(not ", "(or "};
  for (int i = 0; i < 14000; ++i) goal += ops[i % 3];
  goal += "(p)" + std::string(14000, ')');
  const std::string domain = "(define (domain deep) (:predicates (p)) (:action a :effect (p)))";
  const std::string problem = "(define (problem deep-1) (:domain deep) (:goal " + goal + "))";
  ASSERT_GT(problem.size(), 70'000u);
  auto input = load_pddl_text(domain, "d.pddl", problem, "p.pddl");
  ASSERT_FALSE(input.has_value());
  EXPECT_NE(input.error().to_string().find("p.pddl:1:"), std::string::npos);
  EXPECT_NE(input.error().message.find("nesting too deep"), std::string::npos);
}

// Just inside the bound everything downstream (checker, grounder, translator: recursive walks
// over the same formulas) still works, so the bound is not rejecting legitimate input.
TEST(DepthLimitTest, JustInsideTheBoundLoadsGroundsAndTranslates) {
  std::mt19937_64 rng(1616);
  // The surrounding define/section/action parentheses take up to 4 levels.
  const int depth = static_cast<int>(kMaxParseDepth) - 5;
  for (int round = 0; round < 8; ++round) {
    const Place place = kPlaces[round % 4];
    const Nested n = make(place, depth, rng);
    auto input = load_pddl_text(n.domain, "d.pddl", n.problem, "p.pddl");
    ASSERT_TRUE(input.has_value()) << input.error().to_string();
    auto task = ground(*input);
    ASSERT_TRUE(task.has_value()) << task.error().to_string();
    // The translation may reject a disjunctive goal or precondition (beyond PKS), but with a
    // located error, not a crash.
    auto tr = to_knowledge_task(*task);
    if (!tr) {
      EXPECT_FALSE(tr.error().message.empty());
    }
  }
}

}  // namespace
}  // namespace kvp::pddl
