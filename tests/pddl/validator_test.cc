// The validator on hand-written problems: branching on sensing, oneof resolved by observation,
// an unsolvable instance, and malformed plans.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "knowledge/pddl/dot_reader.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/validator.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

using test::data;
using test::ground_files;

ValidationResult check(const GroundTask& t, const PlanTree& plan,
                       const ValidationOptions& options = {}) {
  auto r = validate(t, plan, options);
  EXPECT_TRUE(r.has_value()) << r.error().to_string();
  return *r;
}

TEST(ValidatorTest, SensingActionProducesABranch) {
  const GroundTask t = ground_files("sense_domain.pddl", "sense_problem.pddl");
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  const int through = plan.add_action("go-through", {"left", "right"}, goal);
  const int around = plan.add_action("go-around", {"left", "right"}, goal);
  plan.root = plan.add_observe("sense-door", {"left"}, through, around);
  const ValidationResult r = check(t, plan);
  EXPECT_TRUE(r.valid) << (r.failure ? r.failure->to_string() : "");
  EXPECT_TRUE(r.exhaustive);
  EXPECT_EQ(r.states_checked, 2u);

  // Without the branch, going through fails when the door is closed.
  PlanTree linear;
  linear.add_action("go-through", {"left", "right"});
  const ValidationResult bad = check(t, linear);
  ASSERT_FALSE(bad.valid);
  ASSERT_TRUE(bad.failure.has_value());
  EXPECT_NE(bad.failure->reason.find("precondition of (go-through left right)"), std::string::npos)
      << bad.failure->reason;
  EXPECT_NE(bad.failure->reason.find("(door-open) false"), std::string::npos);
  EXPECT_TRUE(bad.failure->initial_true.empty());  // the state where the door is closed
}

TEST(ValidatorTest, OneofResolvedByObservation) {
  const GroundTask t = ground_files("bombs_domain.pddl", "bombs_problem.pddl");
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  const int dunk3 = plan.add_action("dunk", {"p3", "b", "t"}, goal);
  const int dunk2 = plan.add_action("dunk", {"p2", "b", "t"}, goal);
  const int dunk1 = plan.add_action("dunk", {"p1", "b", "t"}, goal);
  const int sense2 = plan.add_observe("sense", {"p2", "b"}, dunk2, dunk3);
  plan.root = plan.add_observe("sense", {"p1", "b"}, dunk1, sense2);
  const ValidationResult r = check(t, plan);
  EXPECT_TRUE(r.valid) << (r.failure ? r.failure->to_string() : "");
  EXPECT_EQ(r.states_checked, 3u);
  EXPECT_TRUE(r.exhaustive);

  // Same tree, but the last branch dunks p2 again: fails exactly when the bomb is in p3.
  plan.nodes[static_cast<std::size_t>(sense2)].if_false = dunk2;
  const ValidationResult bad = check(t, plan);
  ASSERT_FALSE(bad.valid);
  EXPECT_EQ(bad.failure->initial_true, std::vector<std::string>{"(in p3 b)"});
  EXPECT_NE(bad.failure->reason.find("(in p2 b) false"), std::string::npos) << bad.failure->reason;
  ASSERT_EQ(bad.failure->trace.size(), 2u);
  EXPECT_EQ(bad.failure->trace[0], "(sense p1 b) -> false");
  EXPECT_EQ(bad.failure->trace[1], "(sense p2 b) -> false");
}

TEST(ValidatorTest, UnsolvableInstanceFailsOnOneInitialState) {
  const GroundTask t = ground_files("trap_domain.pddl", "trap_problem.pddl");
  // Pulling `a` works only when `a` is live; pulling `b` afterwards is impossible (jammed).
  PlanTree one;
  one.add_action("pull", {"a"});
  const ValidationResult r1 = check(t, one);
  ASSERT_FALSE(r1.valid);
  EXPECT_EQ(r1.failure->initial_true, std::vector<std::string>{"(live b)"});
  EXPECT_NE(r1.failure->reason.find("goal is not reached: (done) false"), std::string::npos)
      << r1.failure->reason;

  PlanTree two;
  two.root = -1;
  const int pull_b = two.add_action("pull", {"b"});
  two.root = two.add_action("pull", {"a"}, pull_b);
  const ValidationResult r2 = check(t, two);
  ASSERT_FALSE(r2.valid);
  EXPECT_EQ(r2.failure->initial_true, std::vector<std::string>{"(live b)"});
  EXPECT_NE(r2.failure->reason.find("precondition of (pull b)"), std::string::npos);
  EXPECT_NE(r2.failure->reason.find("(not (jammed)) false"), std::string::npos);
}

TEST(ValidatorTest, GoalLeafWithGoalFalseAndUnknownActionAndCycle) {
  const GroundTask t = ground_files("sense_domain.pddl", "sense_problem.pddl");
  PlanTree early;
  early.add_goal();
  const ValidationResult r = check(t, early);
  ASSERT_FALSE(r.valid);
  EXPECT_NE(r.failure->reason.find("goal leaf 'n0' reached but the goal is not: (at right) false"),
            std::string::npos)
      << r.failure->reason;

  PlanTree unknown;
  unknown.add_action("fly", {"left", "right"});
  const ValidationResult u = check(t, unknown);
  ASSERT_FALSE(u.valid);
  EXPECT_NE(u.failure->reason.find("no ground action (fly left right)"), std::string::npos);

  PlanTree cycle;
  cycle.add_action("switch-on", {"left"}, 0);
  ValidationOptions options;
  options.max_steps = 50;
  const ValidationResult c = check(t, cycle, options);
  ASSERT_FALSE(c.valid);
  EXPECT_NE(c.failure->reason.find("cycle"), std::string::npos);

  PlanTree broken;
  broken.add_action("switch-on", {"left"}, 7);
  EXPECT_FALSE(validate(t, broken).has_value());
}

TEST(ValidatorTest, ObservationOnANonSensingActionOrMissingBranch) {
  const GroundTask t = ground_files("sense_domain.pddl", "sense_problem.pddl");
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  plan.root = plan.add_observe("switch-on", {"left"}, goal, goal);
  const ValidationResult r = check(t, plan);
  ASSERT_FALSE(r.valid);
  EXPECT_NE(r.failure->reason.find("senses nothing"), std::string::npos);

  PlanTree half;
  half.root = -1;
  const int g = half.add_goal();
  const int through = half.add_action("go-through", {"left", "right"}, g);
  half.root = half.add_observe("sense-door", {"left"}, through, -1);
  const ValidationResult h = check(t, half);
  ASSERT_FALSE(h.valid);
  EXPECT_NE(h.failure->reason.find("no branch for (door-open) = false"), std::string::npos);
}

TEST(ValidatorTest, SamplesBeyondTheEnumerationBound) {
  // Three free unknown atoms: 8 states; with a bound of 5 the validator samples the rest.
  const std::string d =
      "(define (domain d) (:types k) (:predicates (on ?x - k) (done))"
      " (:action finish :effect (done)))";
  const std::string p =
      "(define (problem x) (:domain d) (:objects a b c - k)"
      " (:init (unknown (on a)) (unknown (on b)) (unknown (on c))) (:goal (done)))";
  auto input = load_pddl_text(d, "d", p, "p");
  ASSERT_TRUE(input.has_value());
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  PlanTree plan;
  plan.add_action("finish", {});
  ValidationOptions options;
  options.max_enumerated = 5;
  options.samples = 20;
  const ValidationResult r = check(*t, plan, options);
  EXPECT_TRUE(r.valid);
  EXPECT_FALSE(r.exhaustive);
  EXPECT_EQ(r.states_checked, 25u);
  options.max_enumerated = 8;
  const ValidationResult all = check(*t, plan, options);
  EXPECT_TRUE(all.exhaustive);
  EXPECT_EQ(all.states_checked, 8u);
}

TEST(ValidatorTest, SuiteEbtcsPlanFromDotIsValid) {
  // A plan for the suite's ebtcs-10 written as DOT, read back and validated on all 10 states.
  const std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg/ebtcs/ebtcs-10";
  if (!std::filesystem::exists(dir + "/d.pddl")) GTEST_SKIP() << "suite not found";
  auto input = load_pddl(dir + "/d.pddl", dir + "/p.pddl");
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  int next = plan.add_action("dunk", {"p9", "b0", "t0"}, goal);
  for (int i = 8; i >= 0; --i) {
    const std::string p = "p" + std::to_string(i);
    const int dunk = plan.add_action("dunk", {p, "b0", "t0"}, goal);
    next = plan.add_observe("sensep", {p, "b0"}, dunk, next);
  }
  // ebtcs starts with the toilet clogged: (nclog t0) is not in :init, so flush first.
  plan.root = plan.add_action("flush", {"t0"}, next);
  auto read = read_dot_plan(plan.to_dot(), "ebtcs.dot");
  ASSERT_TRUE(read.has_value()) << read.error().to_string();
  const ValidationResult r = check(*t, *read);
  EXPECT_TRUE(r.valid) << (r.failure ? r.failure->to_string() : "");
  EXPECT_TRUE(r.exhaustive);
  EXPECT_EQ(r.states_checked, 10u);
}

}  // namespace
}  // namespace kvp::pddl

namespace kvp::pddl {
namespace {

TEST(ValidatorTest, WrongBranchSourceClaimIsCaught) {
  auto input = load_pddl(test::data("sense_domain.pddl"), test::data("sense_problem.pddl"));
  ASSERT_TRUE(input.has_value());
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  // Bogus claim: after sensing the door, (door-open) tells (at right).
  const auto sense = t->find_action("sense-door", {"left"});
  ASSERT_TRUE(sense.has_value());
  ValidationOptions options;
  options.branch_sources.push_back(
      {*t->find_atom("(door-open)"), *t->find_atom("(at right)"), {}, {*sense}});
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  const int through = plan.add_action("go-through", {"left", "right"}, goal);
  const int around = plan.add_action("go-around", {"left", "right"}, goal);
  plan.root = plan.add_observe("sense-door", {"left"}, through, around);
  auto r = validate(*t, plan, options);
  ASSERT_TRUE(r.has_value());
  ASSERT_FALSE(r->valid);
  EXPECT_NE(r->failure->reason.find("observing (door-open) was claimed to tell (at right), but "
                                    "they differ"),
            std::string::npos)
      << r->failure->reason;
}

}  // namespace
}  // namespace kvp::pddl
