// solve_pddl end to end on small hand-written files, and its JSON read back with nlohmann-json.
#include "knowledge/pddl/solve.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "knowledge/pddl/dot_reader.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "temp_dir.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

using nlohmann::json;
using test::data;

PddlSolution solve_ok(const std::string& d, const std::string& p, PddlSolveOptions opt = {}) {
  opt.time_limit_s = 10;
  auto s = solve_pddl(data(d), data(p), opt);
  EXPECT_TRUE(s.has_value()) << s.error().to_string();
  return s ? *s : PddlSolution{};
}

// Checks the JSON form against the solution and the documented schema; returns it parsed.
json check_json(const PddlSolution& s) {
  const std::string text = to_json(s);
  json j = json::parse(text);  // throws (fails the test) on malformed JSON
  EXPECT_EQ(j["status"], std::string(to_string(s.status)));
  EXPECT_EQ(j["reason"], s.reason);
  EXPECT_EQ(j["problem"]["name"], s.problem_name);
  EXPECT_EQ(j["task"]["actions"], s.task.actions);
  EXPECT_GE(j["times"]["total_s"].get<double>(), j["times"]["plan_s"].get<double>());
  if (s.status != PddlStatus::kSolved) return j;
  const json& plan = j["plan"];
  const json& nodes = plan["nodes"];
  EXPECT_EQ(nodes.size(), s.plan.nodes.size());
  EXPECT_EQ(plan["size"]["nodes"], s.size.nodes);
  EXPECT_EQ(plan["size"]["branch_points"], s.size.branch_points);
  EXPECT_EQ(plan["size"]["depth"], s.size.depth);
  EXPECT_EQ(plan["root"], s.plan.root);
  std::size_t branches = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const json& n = nodes[i];
    EXPECT_EQ(n["id"], i);
    const PlanNode& pn = s.plan.nodes[i];
    const std::string kind = n["kind"];
    auto ref_ok = [&](const json& r) {
      return r.is_null() ||
             (r.is_number_integer() && r.get<int>() >= 0 && r.get<std::size_t>() < nodes.size());
    };
    if (kind == "action") {
      EXPECT_EQ(pn.kind, PlanNode::Kind::kAction);
      EXPECT_EQ(n["action"], pn.action);
      EXPECT_EQ(n["args"].get<std::vector<std::string>>(), pn.args);
      EXPECT_TRUE(ref_ok(n["next"]));
    } else if (kind == "branch") {
      ++branches;
      EXPECT_EQ(pn.kind, PlanNode::Kind::kObserve);
      EXPECT_EQ(n["atom"], pn.label());
      EXPECT_EQ(n["predicate"], pn.action);
      EXPECT_TRUE(ref_ok(n["if_true"]));
      EXPECT_TRUE(ref_ok(n["if_false"]));
      EXPECT_FALSE(n["if_true"].is_null() && n["if_false"].is_null());
    } else {
      EXPECT_EQ(kind, "goal");
      EXPECT_EQ(pn.kind, PlanNode::Kind::kGoal);
    }
  }
  EXPECT_EQ(branches, s.size.branch_points);
  EXPECT_TRUE(j["validation"]["valid"].get<bool>());
  EXPECT_EQ(j["validation"]["states_checked"], s.validation->states_checked);
  return j;
}

TEST(SolvePddlTest, SensingActionProducesABranchAndTheJsonSaysSo) {
  const PddlSolution s = solve_ok("sense_domain.pddl", "sense_problem.pddl");
  ASSERT_EQ(s.status, PddlStatus::kSolved) << s.reason;
  ASSERT_TRUE(s.validation.has_value());
  EXPECT_TRUE(s.validation->valid);
  EXPECT_TRUE(s.validation->exhaustive);
  EXPECT_EQ(s.validation->states_checked, 2u);
  EXPECT_EQ(s.size.branch_points, 1u);
  EXPECT_EQ(s.size.tree_branches, 1);
  EXPECT_EQ(s.size.depth, 2);  // sense-door, then go-through or go-around
  const json j = check_json(s);
  bool saw_branch = false;
  for (const json& n : j["plan"]["nodes"]) {
    if (n["kind"] != "branch") continue;
    saw_branch = true;
    EXPECT_EQ(n["atom"], "(door-open)");
    const json& t = j["plan"]["nodes"][n["if_true"].get<std::size_t>()];
    const json& f = j["plan"]["nodes"][n["if_false"].get<std::size_t>()];
    EXPECT_EQ(t["action"], "go-through");
    EXPECT_EQ(f["action"], "go-around");
  }
  EXPECT_TRUE(saw_branch);
  // The DOT form reads back and passes the validator on its own.
  auto plan = read_dot_plan(to_dot(s), "solve.dot");
  ASSERT_TRUE(plan.has_value()) << plan.error().to_string() << "\n" << to_dot(s);
  auto input = load_pddl(data("sense_domain.pddl"), data("sense_problem.pddl"));
  ASSERT_TRUE(input.has_value());
  auto task = ground(*input);
  ASSERT_TRUE(task.has_value());
  auto v = validate(*task, *plan);
  ASSERT_TRUE(v.has_value());
  EXPECT_TRUE(v->valid) << (v->failure ? v->failure->to_string() : "");
}

TEST(SolvePddlTest, OneofResolvedByObservation) {
  const PddlSolution s = solve_ok("bombs_domain.pddl", "bombs_problem.pddl");
  ASSERT_EQ(s.status, PddlStatus::kSolved) << s.reason;
  EXPECT_EQ(s.validation->states_checked, 3u);  // one per member of the oneof
  EXPECT_GE(s.size.branch_points, 1u);
  EXPECT_EQ(s.task.oneofs, 1u);
  EXPECT_GT(s.times.plan_s, 0);
  check_json(s);
}

TEST(SolvePddlTest, GeneralClausesPropagatedAsFactsBecomeKnown) {
  // Whether b is safe follows from the stench and the breeze at a only through 3-literal
  // clauses: beyond Kx sets, kept as constraints with knowledge-only inference steps.
  const PddlSolution s = solve_ok("caves_domain.pddl", "caves_problem.pddl");
  ASSERT_EQ(s.status, PddlStatus::kSolved) << s.reason;
  EXPECT_TRUE(s.validation->valid);
  EXPECT_TRUE(s.validation->exhaustive);
  EXPECT_GT(s.task.knowledge_actions, s.task.actions);  // the inference actions
  EXPECT_GE(s.size.branch_points, 2u);                  // stench and breeze both matter
  // Only PDDL actions in the plan: inference steps are left out.
  for (const PlanNode& n : s.plan.nodes) {
    if (n.kind == PlanNode::Kind::kAction) {
      EXPECT_TRUE(n.action == "move" || n.action == "smell" || n.action == "feel") << n.action;
    }
  }
  check_json(s);
  // Without the clauses' propagation the translation refuses rather than drop them.
  PddlSolveOptions strict;
  strict.translate.clauses = TranslateOptions::Clauses::kReject;
  const PddlSolution r = solve_ok("caves_domain.pddl", "caves_problem.pddl", strict);
  EXPECT_EQ(r.status, PddlStatus::kRejected);
  ASSERT_TRUE(r.rejection.has_value());
  EXPECT_EQ(r.rejection->where.line, 9);
}

// trap has no plan, but its conditional effects on the unknown lever are approximated, so
// the exhausted search proves nothing and the answer says so (here with the exact fallback
// off; with it, see ApproximatedButSmallIsProvenByTheBeliefSearch).
TEST(SolvePddlTest, UnsolvableButApproximatedIsNoPlanFound) {
  PddlSolveOptions no_fallback;
  no_fallback.belief_search.max_initial_states = 0;
  const PddlSolution s = solve_ok("trap_domain.pddl", "trap_problem.pddl", no_fallback);
  EXPECT_EQ(s.status, PddlStatus::kNoPlanFound) << s.reason;
  EXPECT_EQ(s.reason.rfind("no plan found (incomplete: ", 0), 0u) << s.reason;
  EXPECT_FALSE(s.incomplete.empty());
  EXPECT_FALSE(s.validation.has_value());
  const json j = check_json(s);
  EXPECT_TRUE(j["plan"].is_null());
  EXPECT_TRUE(j["validation"].is_null());
}

// The exact belief-state fallback (belief_search.h) decides trap: no plan exists, proven
// on the PDDL semantics; a bound on its search makes it a limit or "no plan found" instead.
TEST(SolvePddlTest, ApproximatedButSmallIsProvenByTheBeliefSearch) {
  const PddlSolution s = solve_ok("trap_domain.pddl", "trap_problem.pddl");
  EXPECT_EQ(s.status, PddlStatus::kUnsolvable) << s.reason;
  EXPECT_NE(s.reason.find("exact belief-state search"), std::string::npos) << s.reason;
  EXPECT_FALSE(s.incomplete.empty());
  check_json(s);
  PddlSolveOptions tiny;
  tiny.belief_search.max_bytes = 0;  // the first world interned is already too much
  const PddlSolution t = solve_ok("trap_domain.pddl", "trap_problem.pddl", tiny);
  EXPECT_EQ(t.status, PddlStatus::kNoPlanFound) << t.reason;
  EXPECT_NE(t.reason.find("stopped"), std::string::npos) << t.reason;
}

TEST(SolvePddlTest, CancelledSearchIsALimit) {
  std::atomic<bool> cancel{true};
  PddlSolveOptions opt;
  opt.cancel = &cancel;
  const PddlSolution s = solve_ok("bombs_domain.pddl", "bombs_problem.pddl", opt);
  EXPECT_EQ(s.status, PddlStatus::kLimit) << s.reason;
  check_json(s);
}

TEST(SolvePddlTest, BadInputFailsWithFileLineColumn) {
  auto syntax = solve_pddl(data("bad_unclosed.pddl"), data("sense_problem.pddl"));
  ASSERT_FALSE(syntax.has_value());
  EXPECT_EQ(syntax.error().where.line, 7);
  EXPECT_EQ(syntax.error().where.column, 1);
  EXPECT_EQ(syntax.error().to_string().rfind(data("bad_unclosed.pddl") + ":7:1: error: ", 0), 0u)
      << syntax.error().to_string();
  auto undefined = solve_pddl(data("bombs_domain.pddl"), data("bad_undefined_object.pddl"));
  ASSERT_FALSE(undefined.has_value());
  EXPECT_EQ(undefined.error().to_string().rfind(
                data("bad_undefined_object.pddl") + ":4:27: error: undefined object 'b2'", 0),
            0u)
      << undefined.error().to_string();
  auto missing = solve_pddl(data("no_such_domain.pddl"), data("sense_problem.pddl"));
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("cannot read"), std::string::npos);
}

TEST(SolvePddlTest, RejectionIsAStatusWithTheSourcePosition) {
  // A clause over an atom that actions change cannot be kept as a static constraint.
  kvp::test::TempDir dir("pddl_solve_test");
  const std::string d = dir.write("d.pddl",
                                  "(define (domain d) (:predicates (p) (q) (done))\n"
                                  " (:action flip :effect (and (not (p)) (done))))\n");
  const std::string p = dir.write("p.pddl",
                                  "(define (problem x) (:domain d)\n"
                                  "  (:init (or (p) (q) (done)))\n"
                                  "  (:goal (done)))\n");
  auto s = solve_pddl(d, p);
  ASSERT_TRUE(s.has_value()) << s.error().to_string();
  ASSERT_EQ(s->status, PddlStatus::kRejected) << s->reason;
  ASSERT_TRUE(s->rejection.has_value());
  EXPECT_EQ(s->rejection->where.line, 2);
  EXPECT_EQ(s->rejection->where.column, 10);
  const json j = check_json(*s);
  EXPECT_EQ(j["rejection"]["line"], 2);
  EXPECT_EQ(j["rejection"]["column"], 10);
  EXPECT_EQ(j["rejection"]["file"], p);
}

// plan_size walks the plan with an explicit stack: a path of 300000 steps (more frames than
// the call stack holds with the recursive walk) is measured, shared sub-plans once.
TEST(SolvePddlTest, PlanSizeOfAVeryDeepPlan) {
  PlanTree plan;
  const int goal = plan.add_goal();
  int next = goal;
  const int steps = 300'000;
  for (int i = 0; i < steps; ++i) next = plan.add_action("a", {}, next);
  const int branch = plan.add_observe("p", {}, next, next);  // both outcomes share the path
  plan.root = branch;
  const PlanSize size = plan_size(plan);
  EXPECT_EQ(size.depth, steps);
  EXPECT_EQ(size.tree_steps, 2.0 * steps);
  EXPECT_EQ(size.tree_branches, 1.0);
  EXPECT_EQ(size.branch_points, 1u);
}

TEST(SolvePddlTest, LooksLikePddl) {
  kvp::test::TempDir dir("pddl_solve_test");
  EXPECT_TRUE(looks_like_pddl(data("sense_domain.pddl")));  // by extension
  EXPECT_TRUE(looks_like_pddl(dir.write("pfile3", "; a comment\n\n  ( DEFINE (problem p) )")));
  EXPECT_TRUE(looks_like_pddl(dir.write("x.PDDL", "")));
  EXPECT_FALSE(looks_like_pddl(dir.write("d.kvp", "(domain x)")));
  EXPECT_FALSE(looks_like_pddl(dir.write("e.txt", "(defined x)")));
  EXPECT_FALSE(looks_like_pddl(dir.write("f.txt", "define (x)")));
  EXPECT_FALSE(looks_like_pddl((std::filesystem::temp_directory_path() / "kvp-none").string()));
}

}  // namespace
}  // namespace kvp::pddl
