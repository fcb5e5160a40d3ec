// The exact belief-state fallback (knowledge/pddl/belief_search.h): its plans pass the
// independent validator on every initial state, it solves what the knowledge-loss
// approximation loses (conformant switches, localize), and it proves unsolvability only on
// problems that really have no plan.
#include "knowledge/pddl/belief_search.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/validator.h"

namespace kvp::pddl {
namespace {

class Files {
 public:
  explicit Files(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() / ("kvp_belief_search_" + name)) {
    std::filesystem::create_directories(dir_);
  }
  ~Files() { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path dir_;
};

// n switches, (on s_i) unknown; fix-on makes (ok s_i) when it is on, fix-off when it is off
// (only when `both`). Goal: every (ok s_i). With both a conformant plan exists (fix-on and
// fix-off each switch), which the knowledge-loss approximation loses; with fix-on alone
// no plan exists (nothing senses the switches).
std::pair<std::string, std::string> switches(int n, bool both) {
  std::string domain =
      "(define (domain switches) (:types sw)\n"
      " (:predicates (on ?s - sw) (ok ?s - sw))\n"
      " (:action fix-on :parameters (?s - sw) :effect (when (on ?s) (ok ?s)))\n";
  if (both)
    domain += " (:action fix-off :parameters (?s - sw) :effect (when (not (on ?s)) (ok ?s)))\n";
  domain += ")\n";
  std::string objects, init, goal;
  for (int i = 0; i < n; ++i) {
    objects += "s" + std::to_string(i) + " ";
    init += "(unknown (on s" + std::to_string(i) + ")) ";
    goal += "(ok s" + std::to_string(i) + ") ";
  }
  return {domain, "(define (problem sw) (:domain switches)\n (:objects " + objects +
                      "- sw)\n (:init " + init + ")\n (:goal (and " + goal + ")))\n"};
}

TEST(BeliefSearchTest, SolvesWhatTheApproximationLosesAndProvesOnlyWhatHolds) {
  for (int n = 1; n <= 5; ++n) {
    for (bool both : {true, false}) {
      const auto [domain, problem] = switches(n, both);
      Files files("sw" + std::to_string(n) + (both ? "b" : "o"));
      auto s = solve_pddl(files.write("d.pddl", domain), files.write("p.pddl", problem));
      ASSERT_TRUE(s.has_value()) << s.error().to_string();
      ASSERT_FALSE(s->incomplete.empty());  // the translation approximates the effects
      if (both) {
        ASSERT_EQ(s->status, PddlStatus::kSolved) << s->reason;
        ASSERT_TRUE(s->validation.has_value());
        EXPECT_TRUE(s->validation->valid);
        EXPECT_TRUE(s->validation->exhaustive);
        EXPECT_EQ(s->validation->states_checked, std::size_t{1} << n);
      } else {
        EXPECT_EQ(s->status, PddlStatus::kUnsolvable) << s->reason;
        EXPECT_NE(s->reason.find("exact belief-state search"), std::string::npos) << s->reason;
      }
    }
  }
}

// Seeded random contingent tasks: unknown atoms (some in a oneof), actions with random
// preconditions and conditional effects, sensing actions. Every plan found must pass the
// validator exhaustively; both outcomes must occur.
TEST(BeliefSearchTest, RandomTasksPlansPassTheValidator) {
  std::mt19937_64 rng(20261217);
  int solved = 0, unsolvable = 0;
  for (int round = 0; round < 60; ++round) {
    const int atoms = std::uniform_int_distribution<int>(3, 6)(rng);
    auto atom = [&](int i) { return "(a" + std::to_string(i) + ")"; };
    auto lit = [&]() {
      const int i = std::uniform_int_distribution<int>(0, atoms - 1)(rng);
      return rng() % 2 ? atom(i) : "(not " + atom(i) + ")";
    };
    std::string preds, domain;
    for (int i = 0; i < atoms; ++i) preds += atom(i) + " ";
    domain = "(define (domain rnd) (:predicates " + preds + ")\n";
    const int actions = std::uniform_int_distribution<int>(2, 6)(rng);
    for (int k = 0; k < actions; ++k) {
      domain += " (:action act" + std::to_string(k);
      if (rng() % 2) domain += " :precondition " + lit();
      domain += " :effect (and";
      const int effects = std::uniform_int_distribution<int>(1, 3)(rng);
      for (int e = 0; e < effects; ++e) {
        const int target = std::uniform_int_distribution<int>(0, atoms - 1)(rng);
        const std::string eff = rng() % 3 ? atom(target) : "(not " + atom(target) + ")";
        domain += rng() % 2 ? " " + eff : " (when " + lit() + " " + eff + ")";
      }
      domain += "))\n";
    }
    const int sensors = std::uniform_int_distribution<int>(0, 2)(rng);
    for (int k = 0; k < sensors; ++k) {
      domain += " (:action look" + std::to_string(k) + " :observe " +
                atom(std::uniform_int_distribution<int>(0, atoms - 1)(rng)) + ")\n";
    }
    domain += ")\n";
    std::string init = "(unknown (a0)) (unknown (a1))";
    if (atoms > 4) init += " (oneof (a3) (a4))";
    const std::string problem = "(define (problem rnd) (:domain rnd) (:init " + init +
                                ") (:goal (and " + lit() + " " + lit() + ")))\n";
    Files files("rnd" + std::to_string(round));
    auto input = load_pddl(files.write("d.pddl", domain), files.write("p.pddl", problem));
    ASSERT_TRUE(input.has_value()) << input.error().to_string() << "\n" << domain << problem;
    auto task = ground(*input);
    if (!task) continue;  // e.g. a goal literal on an atom no action or :init can make true
    const BeliefSearchResult r = belief_search(*task);
    SCOPED_TRACE(domain + problem + r.summary);
    ASSERT_NE(r.status, BeliefStatus::kLimit);
    ASSERT_NE(r.status, BeliefStatus::kTooLarge);
    if (r.status == BeliefStatus::kSolved) {
      ++solved;
      auto v = validate(*task, r.plan);
      ASSERT_TRUE(v.has_value()) << v.error().to_string();
      EXPECT_TRUE(v->valid) << (v->failure ? v->failure->to_string() : "");
      EXPECT_TRUE(v->exhaustive);
    } else if (r.status == BeliefStatus::kUnsolvable) {
      ++unsolvable;
    }
  }
  EXPECT_GT(solved, 5);
  EXPECT_GT(unsolvable, 0);
}

// A stopped search proves nothing: with the cancel flag set, the unsolvable switches are a
// limit, not "unsolvable".
TEST(BeliefSearchTest, CancelledIsALimitNeverAProof) {
  const auto [domain, problem] = switches(4, false);
  Files files("cancel");
  auto input = load_pddl(files.write("d.pddl", domain), files.write("p.pddl", problem));
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  auto task = ground(*input);
  ASSERT_TRUE(task.has_value()) << task.error().to_string();
  EXPECT_EQ(belief_search(*task).status, BeliefStatus::kUnsolvable);
  std::atomic<bool> cancel{true};
  BeliefSearchOptions opt;
  opt.cancel = &cancel;
  EXPECT_EQ(belief_search(*task, opt).status, BeliefStatus::kLimit);
}

TEST(BeliefSearchTest, LocalizeIsSolvedAndValidated) {
  const std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg/localize/localize5/";
  if (!std::filesystem::exists(dir + "p.pddl")) GTEST_SKIP() << "no CLG suite at " << dir;
  auto s = solve_pddl(dir + "d.pddl", dir + "p.pddl");
  ASSERT_TRUE(s.has_value()) << s.error().to_string();
  ASSERT_EQ(s->status, PddlStatus::kSolved) << s->reason;
  EXPECT_TRUE(s->validation->valid);
  EXPECT_TRUE(s->validation->exhaustive);
  EXPECT_EQ(s->validation->states_checked, 19u);
  EXPECT_GT(s->size.branch_points, 0u);
}

}  // namespace
}  // namespace kvp::pddl
