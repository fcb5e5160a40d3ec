// Grounding of the hand-written domains: reachability, static pruning, folding, init.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

using test::data;
using test::ground_files;

std::vector<std::string> labels(const GroundTask& t) {
  std::vector<std::string> out;
  for (const GroundAction& a : t.actions) out.push_back(a.label());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(GrounderTest, StaticPredicatePrunesAndIsFoldedAway) {
  const GroundTask t = ground_files("sense_domain.pddl", "sense_problem.pddl");
  // (adj left right) only: nothing moves right-to-left; sensing from `right` becomes reachable.
  EXPECT_EQ(labels(t), (std::vector<std::string>{
                           "(go-around left right)", "(go-through left right)", "(sense-door left)",
                           "(sense-door right)", "(switch-on left)", "(switch-on right)"}));
  EXPECT_FALSE(t.find_atom("(adj left right)").has_value());  // static and known: folded
  ASSERT_TRUE(t.find_atom("(door-open)").has_value());
  const int door = *t.find_atom("(door-open)");
  EXPECT_EQ(t.unknown, std::vector<int>{door});
  ASSERT_EQ(t.init_true.size(), 1u);
  EXPECT_EQ(t.atom_names[static_cast<std::size_t>(t.init_true[0])], "(at left)");
  const auto sense = t.find_action("sense-door", {"left"});
  ASSERT_TRUE(sense.has_value());
  EXPECT_EQ(t.actions[*sense].observe, door);
  // go-through's precondition lost (adj left right) and keeps the two fluent literals.
  const GroundAction& go = t.actions[*t.find_action("go-through", {"left", "right"})];
  ASSERT_EQ(go.precondition.kind, GroundFormula::Kind::kAnd);
  EXPECT_EQ(go.precondition.children.size(), 2u);
  // switch-on keeps its conditional effect on the unknown atom.
  const GroundAction& sw = t.actions[*t.find_action("switch-on", {"left"})];
  ASSERT_EQ(sw.effects.size(), 1u);
  EXPECT_EQ(sw.effects[0].condition.kind, GroundFormula::Kind::kLiteral);
  EXPECT_EQ(sw.effects[0].condition.literal.atom, door);
  EXPECT_EQ(t.goal.kind, GroundFormula::Kind::kLiteral);
}

TEST(GrounderTest, UncertainStaticAtomsStayAndOneofIsKept) {
  const GroundTask t = ground_files("bombs_domain.pddl", "bombs_problem.pddl");
  // `in` is static but unknown: its three atoms stay, as the oneof's literals.
  ASSERT_EQ(t.oneof.size(), 1u);
  EXPECT_EQ(t.oneof[0].size(), 3u);
  EXPECT_EQ(t.unknown.size(), 3u);
  EXPECT_EQ(t.actions.size(), 3u /*sense*/ + 3u /*dunk*/ + 1u /*flush*/);
  const GroundAction& dunk = t.actions[*t.find_action("dunk", {"p2", "b", "t"})];
  std::vector<GroundLiteral> pre;
  ASSERT_TRUE(dunk.precondition.is_conjunction_of_literals());
  dunk.precondition.collect_literals(pre);
  EXPECT_EQ(pre.size(), 2u);
  EXPECT_FALSE(t.find_action("dunk", {"b", "p2", "t"}).has_value());  // types respected
}

TEST(GrounderTest, ClausesAndNegativeInitLiterals) {
  const GroundTask t = ground_files("trap_domain.pddl", "clauses_problem.pddl");
  EXPECT_EQ(t.clauses.size(), 2u);
  EXPECT_EQ(t.unknown.size(), 3u);  // live a, live b, live c
  EXPECT_TRUE(t.oneof.empty());
}

TEST(GrounderTest, UnreachableGoalFoldsToFalse) {
  const std::string d =
      "(define (domain d) (:predicates (p) (q) (r))"
      " (:action a :precondition (p) :effect (q))"
      " (:action b :precondition (r) :effect (p)))";
  const std::string p = "(define (problem x) (:domain d) (:init (q)) (:goal (p)))";
  auto input = load_pddl_text(d, "d", p, "p");
  ASSERT_TRUE(input.has_value());
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->actions.empty());  // (p) and (r) are never reachable
  EXPECT_EQ(t->goal.kind, GroundFormula::Kind::kFalse);
}

TEST(GrounderTest, EqualityAndNegatedStaticAtoms) {
  const std::string d =
      "(define (domain d) (:types x) (:predicates (blocked ?a - x) (at ?a - x))"
      " (:action go :parameters (?a ?b - x)"
      "  :precondition (and (at ?a) (not (= ?a ?b)) (not (blocked ?b)))"
      "  :effect (and (not (at ?a)) (at ?b))))";
  const std::string p =
      "(define (problem q) (:domain d) (:objects u v w - x) (:init (at u) (blocked w))"
      " (:goal (at v)))";
  auto input = load_pddl_text(d, "d", p, "p");
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  std::vector<std::string> got = labels(*t);
  EXPECT_EQ(got, (std::vector<std::string>{"(go u v)", "(go v u)"}));
}

}  // namespace
}  // namespace kvp::pddl
