// "No plan exists" only when it is proven: an approximated translation whose search space is
// exhausted says "no plan found (incomplete: ...)". The problems here have plans that the
// knowledge-loss approximation loses, checked by the independent validator, and proven
// unsolvable problems with an exact translation.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/pddl/validator.h"
#include "temp_dir.h"

namespace kvp::pddl {
namespace {

// A conformant problem of n switches: (s_i) unknown; `fix-on i` makes (ok i) when s_i holds,
// `fix-off i` when it does not; goal: every (ok i). The plan "fix-on i, fix-off i" for every
// i (in a seeded random order) works in every initial state, but each step's effect depends
// on an unknown condition: the knowledge-loss approximation never knows (ok i).
struct Switches {
  std::string domain, problem;
  PlanTree plan;
};

std::string sw_name(int i) { return "s" + std::to_string(i); }

Switches switches(int n, std::mt19937_64& rng) {
  Switches s;
  s.domain =
      "(define (domain switches) (:types sw)\n"
      " (:predicates (on ?s - sw) (ok ?s - sw))\n"
      " (:action fix-on :parameters (?s - sw) :effect (when (on ?s) (ok ?s)))\n"
      " (:action fix-off :parameters (?s - sw) :effect (when (not (on ?s)) (ok ?s))))\n";
  std::string objects, init, goal;
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    objects += sw_name(i) + " ";
    init += "(unknown (on " + sw_name(i) + ")) ";
    goal += "(ok " + sw_name(i) + ") ";
    order.push_back(i);
  }
  std::shuffle(order.begin(), order.end(), rng);
  s.problem = "(define (problem switches-" + std::to_string(n) +
              ") (:domain switches)\n (:objects " + objects + "- sw)\n (:init " + init +
              ")\n (:goal (and " + goal + ")))\n";
  // The plan, built back to front: a goal leaf, then the steps.
  std::vector<std::pair<std::string, int>> steps;
  std::bernoulli_distribution on_first(0.5);
  for (int i : order) {
    steps.emplace_back(on_first(rng) ? "fix-on" : "fix-off", i);
    steps.emplace_back(steps.back().first == "fix-on" ? "fix-off" : "fix-on", i);
  }
  int next = s.plan.add_goal();
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    next = s.plan.add_action(it->first, {sw_name(it->second)}, next);
  }
  s.plan.root = next;
  return s;
}

TEST(NoOverclaimTest, AnApproximationThatLosesThePlanSaysNoPlanFound) {
  std::mt19937_64 rng(16);
  int not_solved = 0;
  for (int n = 1; n <= 4; ++n) {
    const Switches sw = switches(n, rng);
    kvp::test::TempDir files("no_overclaim_switches" + std::to_string(n));
    const std::string d = files.write("d.pddl", sw.domain);
    const std::string p = files.write("p.pddl", sw.problem);

    // A plan exists: the independent validator accepts it on every initial state.
    auto input = load_pddl(d, p);
    ASSERT_TRUE(input.has_value()) << input.error().to_string();
    auto task = ground(*input);
    ASSERT_TRUE(task.has_value()) << task.error().to_string();
    auto valid = validate(*task, sw.plan);
    ASSERT_TRUE(valid.has_value());
    ASSERT_TRUE(valid->valid) << (valid->failure ? valid->failure->to_string() : "");
    ASSERT_TRUE(valid->exhaustive);

    PddlSolveOptions opt;
    opt.time_limit_s = 20;
    opt.belief_search.max_initial_states = 0;  // no exact fallback: the translation alone
    auto s = solve_pddl(d, p, opt);
    ASSERT_TRUE(s.has_value()) << s.error().to_string();
    // Either the planner finds a plan (a better translation), or it must not claim that none
    // exists.
    if (s->status == PddlStatus::kSolved) continue;
    ++not_solved;
    EXPECT_EQ(s->status, PddlStatus::kNoPlanFound) << s->reason;
    EXPECT_EQ(s->reason.rfind("no plan found (incomplete: ", 0), 0u) << s->reason;
    EXPECT_EQ(s->reason.find("no plan exists"), std::string::npos) << s->reason;
    EXPECT_EQ(s->reason.find("no contingent plan exists"), std::string::npos) << s->reason;
    ASSERT_FALSE(s->incomplete.empty());
    EXPECT_NE(s->incomplete[0].find("conditional effects approximated"), std::string::npos);
    const auto j = nlohmann::json::parse(to_json(*s));
    EXPECT_EQ(j["status"], "no-plan-found");
    EXPECT_EQ(j["incomplete"].size(), s->incomplete.size());
  }
  // Today's translation loses these plans; the test is about what it then says.
  EXPECT_GT(not_solved, 0);
}

// With an exact translation an exhausted search is a proof: "unsolvable". Door problems: the
// goal room lies behind a door that is closed in every initial state consistent with :init
// (a oneof over the other doors), or behind no door at all.
TEST(NoOverclaimTest, AnExactTranslationProvesUnsolvable) {
  std::mt19937_64 rng(1616);
  for (int n = 2; n <= 5; ++n) {
    std::string objects, init = "(at r0) ", oneof = "(oneof";
    const int blocked = std::uniform_int_distribution<int>(1, n)(rng);
    for (int i = 1; i <= n; ++i) {
      objects += "r" + std::to_string(i) + " ";
      init += "(adj r0 r" + std::to_string(i) + ") ";
      if (i != blocked) oneof += " (open r" + std::to_string(i) + ")";
    }
    init += oneof + ")";
    const std::string domain =
        "(define (domain rooms) (:types room)\n"
        " (:predicates (at ?r - room) (adj ?a ?b - room) (open ?r - room))\n"
        " (:action look :parameters (?r - room) :observe (open ?r))\n"
        " (:action go :parameters (?a ?b - room)\n"
        "   :precondition (and (at ?a) (adj ?a ?b) (open ?b))\n"
        "   :effect (and (not (at ?a)) (at ?b))))\n";
    const std::string problem = "(define (problem rooms-1) (:domain rooms)\n (:objects r0 " +
                                objects + "- room)\n (:init " + init + ")\n (:goal (at r" +
                                std::to_string(blocked) + ")))\n";
    kvp::test::TempDir files("no_overclaim_rooms" + std::to_string(n));
    auto s = solve_pddl(files.write("d.pddl", domain), files.write("p.pddl", problem));
    ASSERT_TRUE(s.has_value()) << s.error().to_string();
    EXPECT_TRUE(s->incomplete.empty()) << s->incomplete[0];
    EXPECT_EQ(s->status, PddlStatus::kUnsolvable) << s->reason;
  }
}

}  // namespace
}  // namespace kvp::pddl
