// End to end through the knowledge layer: PDDL -> ground -> knowledge Task -> the knowledge
// planner -> its DOT output -> this front end's DOT reader -> the independent PDDL validator.
#include <gtest/gtest.h>

#include <string>

#include "knowledge/extern_oracle.h"
#include "knowledge/pddl/dot_reader.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/pddl/validator.h"
#include "knowledge/plan_tree.h"
#include "knowledge/planner.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;
using test::data;

struct EndToEnd {
  kn::PlanStatus status = kn::PlanStatus::kUnsolvable;
  ValidationResult validation;
  std::string dot;
};

EndToEnd solve_and_validate(const std::string& domain, const std::string& problem,
                            const TranslateOptions& translate_options = {}, bool use_links = true) {
  EndToEnd out;
  auto input = load_pddl(data(domain), data(problem));
  EXPECT_TRUE(input.has_value()) << input.error().to_string();
  auto ground_task = ground(*input);
  EXPECT_TRUE(ground_task.has_value());
  auto translation = to_knowledge_task(*ground_task, translate_options);
  EXPECT_TRUE(translation.has_value()) << translation.error().to_string();
  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::PlannerOptions options;
  options.time_limit_s = 10;
  const kn::PlanResult r = kn::plan(translation->task, oracle, options);
  out.status = r.status;
  if (r.status != kn::PlanStatus::kSolved) return out;
  out.dot = kn::to_dot(translation->task, r.plan);
  auto plan = read_dot_plan(out.dot, "planner.dot");
  EXPECT_TRUE(plan.has_value()) << plan.error().to_string() << "\n" << out.dot;
  ValidationOptions options_v;
  if (use_links) {
    for (const ObservationLink& l : translation->links) {
      options_v.branch_sources.push_back({l.observed, l.informed, l.establishers, l.assigners});
    }
  }
  auto v = validate(*ground_task, *plan, options_v);
  EXPECT_TRUE(v.has_value());
  out.validation = *v;
  return out;
}

TEST(PlannerIntegrationTest, OneofResolvedByObservationSolvedAndValidated) {
  const EndToEnd e = solve_and_validate("bombs_domain.pddl", "bombs_problem.pddl");
  ASSERT_EQ(e.status, kn::PlanStatus::kSolved);
  EXPECT_TRUE(e.validation.valid) << (e.validation.failure ? e.validation.failure->to_string() : "")
                                  << e.dot;
  EXPECT_TRUE(e.validation.exhaustive);
  EXPECT_EQ(e.validation.states_checked, 3u);
}

TEST(PlannerIntegrationTest, SensingBranchSolvedAndValidated) {
  const EndToEnd e = solve_and_validate("sense_domain.pddl", "sense_problem.pddl");
  ASSERT_EQ(e.status, kn::PlanStatus::kSolved);
  EXPECT_TRUE(e.validation.valid) << (e.validation.failure ? e.validation.failure->to_string() : "")
                                  << e.dot;
  EXPECT_NE(e.dot.find("shape=box"), std::string::npos) << e.dot;  // it had to branch
}

TEST(PlannerIntegrationTest, CorrelatedEffectSolvedThroughObservationLinks) {
  // do-stain makes (stain sK) equal (ill iK); inspecting a dye then tells the illness.
  const EndToEnd e = solve_and_validate("stain_domain.pddl", "stain_problem.pddl");
  ASSERT_EQ(e.status, kn::PlanStatus::kSolved);
  EXPECT_TRUE(e.validation.valid) << (e.validation.failure ? e.validation.failure->to_string() : "")
                                  << e.dot;
  EXPECT_EQ(e.validation.states_checked, 3u);
  // The same plan read without the links branches on an atom nobody observed: rejected.
  const EndToEnd unlinked =
      solve_and_validate("stain_domain.pddl", "stain_problem.pddl", {}, /*use_links=*/false);
  ASSERT_EQ(unlinked.status, kn::PlanStatus::kSolved);
  EXPECT_FALSE(unlinked.validation.valid);
  // And without links in the translation, the knowledge level cannot solve it.
  TranslateOptions no_links;
  no_links.observation_links = false;
  EXPECT_NE(solve_and_validate("stain_domain.pddl", "stain_problem.pddl", no_links).status,
            kn::PlanStatus::kSolved);
}

TEST(PlannerIntegrationTest, UnsolvableInstanceIsNotSolved) {
  const EndToEnd e = solve_and_validate("trap_domain.pddl", "trap_problem.pddl");
  EXPECT_NE(e.status, kn::PlanStatus::kSolved);
}

TEST(ValidatorTest, BranchOnAnAtomNeedsAnEarlierObservation) {
  auto input = load_pddl(data("sense_domain.pddl"), data("sense_problem.pddl"));
  ASSERT_TRUE(input.has_value());
  auto t = ground(*input);
  ASSERT_TRUE(t.has_value());
  // The knowledge layer's form: the sensing step, then a box naming the atom.
  const std::string dot =
      "digraph plan {\n  0 [label=\"sense-door(left)\"];\n  0 -> 1;\n"
      "  1 [label=\"door-open\" shape=box];\n  1 -> 2 [label=\"true\"];\n"
      "  1 -> 3 [label=\"false\"];\n  2 [label=\"go-through(left, right)\"];\n  2 -> 4;\n"
      "  3 [label=\"go-around(left, right)\"];\n  3 -> 4;\n"
      "  4 [label=\"Goal!\" peripheries=2];\n}\n";
  auto plan = read_dot_plan(dot, "k.dot");
  ASSERT_TRUE(plan.has_value()) << plan.error().to_string();
  auto ok = validate(*t, *plan);
  ASSERT_TRUE(ok.has_value());
  EXPECT_TRUE(ok->valid) << (ok->failure ? ok->failure->to_string() : "");
  // Without the sensing step the branch peeks at the hidden state: rejected.
  std::string cheat = dot;
  cheat.replace(cheat.find("sense-door(left)"), 16, "switch-on(left)");
  auto cheating = read_dot_plan(cheat, "k.dot");
  ASSERT_TRUE(cheating.has_value());
  auto bad = validate(*t, *cheating);
  ASSERT_TRUE(bad.has_value());
  ASSERT_FALSE(bad->valid);
  EXPECT_NE(bad->failure->reason.find("which no earlier step observed"), std::string::npos)
      << bad->failure->reason;
}

}  // namespace
}  // namespace kvp::pddl
