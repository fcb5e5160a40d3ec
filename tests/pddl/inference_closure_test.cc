// The inference actions of kept constraints (unit propagation of static clauses, ex falso) are
// automatic (TranslateOptions::inference_as_closure): the planner closes every state under
// them instead of searching them as steps, and a branch outcome that the closure shows to be
// contradictory is an impossible outcome. As steps, the search was free to choose such an
// outcome and reach the goal by ex falso: wumpus10 never closed a branch.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "knowledge/extern_oracle.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/planner.h"
#include "knowledge/relaxation.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;

std::string wumpus05(const std::string& file) {
  return std::string(KVP_SHARED_DATA) + "/contingent-clg/wumpus/wumpus05/" + file;
}

Translation translate_wumpus05(const TranslateOptions& options) {
  auto input = load_pddl(wumpus05("d.pddl"), wumpus05("p.pddl"));
  if (!input) throw std::runtime_error(input.error().to_string());
  auto g = ground(*input);
  if (!g) throw std::runtime_error(g.error().to_string());
  auto t = to_knowledge_task(*g, options);
  if (!t) throw std::runtime_error(t.error().to_string());
  return std::move(*t);
}

// Plan steps that are knowledge-only inference (no PDDL action behind them).
int inference_steps(const TranslateOptions& options) {
  const Translation t = translate_wumpus05(options);
  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::PlannerOptions popt;
  popt.time_limit_s = 30;
  const kn::PlanResult r = kn::plan(t.task, oracle, popt);
  EXPECT_EQ(r.status, kn::PlanStatus::kSolved) << r.reason;
  int n = 0;
  for (const kn::PlanNode& node : r.plan.nodes())
    if (node.kind == kn::PlanNode::Kind::kStep &&
        t.source_action[static_cast<std::size_t>(node.action)] == Translation::kNoSource)
      ++n;
  return n;
}

TEST(InferenceClosure, PlansHaveNoInferenceSteps) {
  if (!std::filesystem::exists(wumpus05("p.pddl"))) GTEST_SKIP() << "no CLG suite";
  EXPECT_EQ(inference_steps(TranslateOptions{}), 0);
  TranslateOptions as_steps;
  as_steps.inference_as_closure = false;
  EXPECT_GT(inference_steps(as_steps), 0);  // what the option changes
}

TEST(InferenceClosure, Wumpus05IsSolvedAndValidatedExhaustively) {
  if (!std::filesystem::exists(wumpus05("p.pddl"))) GTEST_SKIP() << "no CLG suite";
  PddlSolveOptions opt;
  opt.time_limit_s = 30;
  auto s = solve_pddl(wumpus05("d.pddl"), wumpus05("p.pddl"), opt);
  ASSERT_TRUE(s.has_value()) << s.error().to_string();
  EXPECT_EQ(s->status, PddlStatus::kSolved) << s->reason;
  ASSERT_TRUE(s->validation.has_value());
  EXPECT_TRUE(s->validation->valid);
  EXPECT_TRUE(s->validation->exhaustive);
}

// FF value of the initial state of wumpus05.
int initial_ff(const TranslateOptions& options) {
  const Translation t = translate_wumpus05(options);
  const kn::RelaxedTask relaxed(t.task);
  kn::FFHeuristic ff(relaxed);
  return ff.evaluate(t.task.initial_state(), relaxed.goal_facts(), nullptr);
}

TEST(InferenceClosure, TheRelaxedPlanWalksToTheGold) {
  if (!std::filesystem::exists(wumpus05("p.pddl"))) GTEST_SKIP() << "no CLG suite";
  // The agent starts at p1-1 and the gold is at p5-5: a relaxed plan that grabs it moves at
  // least the Manhattan distance, 8 steps, and grabs once (inference is free).
  EXPECT_GE(initial_ff(TranslateOptions{}), 9);
  // With the ex-falso rules in the relaxation, which reaches both outcomes of every sensing,
  // sensing next to the start and declaring the goal by a contradiction is shorter.
  TranslateOptions with;
  with.ex_falso_in_heuristic = true;
  EXPECT_LT(initial_ff(with), 9);
}

}  // namespace
}  // namespace kvp::pddl
