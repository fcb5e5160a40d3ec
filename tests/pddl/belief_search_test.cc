// The exact belief-state fallback (knowledge/pddl/belief_search.h): its plans pass the
// independent validator on every initial state, it solves what the knowledge-loss
// approximation loses (conformant switches, localize), and it proves unsolvability only on
// problems that really have no plan.
#include "knowledge/pddl/belief_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/initial_states.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/validator.h"
#include "temp_dir.h"

namespace kvp::pddl {
namespace {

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
      kvp::test::TempDir files("belief_search_sw" + std::to_string(n) + (both ? "b" : "o"));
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

// An independent, naive check of "no plan exists": is there a plan of at most `depth` steps
// from `belief` (every world satisfies the goal, or some action applies in every world and
// each of its outcomes has a plan of depth - 1)? Memoised on (belief, depth); tiny tasks only.
class Naive {
 public:
  explicit Naive(const GroundTask& t) : t_(t) {}
  bool plan_within(std::vector<State> b, int depth) {
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    bool goal = true;
    for (const State& w : b) goal = goal && t_.goal.holds(w);
    if (goal) return true;
    if (depth == 0) return false;
    std::string key = std::to_string(depth) + ":";
    for (const State& w : b)
      for (bool v : w) key += v ? '1' : '0';
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    bool found = false;
    for (const GroundAction& a : t_.actions) {
      std::vector<State> next;
      bool ok = true;
      for (const State& w : b) {
        if (!a.precondition.holds(w)) {
          ok = false;
          break;
        }
        State n = w;
        for (const GroundEffect& e : a.effects)
          if (e.condition.holds(w))
            for (int d : e.del) n[static_cast<std::size_t>(d)] = false;
        for (const GroundEffect& e : a.effects)
          if (e.condition.holds(w))
            for (int d : e.add) n[static_cast<std::size_t>(d)] = true;
        next.push_back(std::move(n));
      }
      if (!ok) continue;
      std::vector<State> yes, no;
      for (const State& n : next) {
        (a.observe && n[static_cast<std::size_t>(*a.observe)] ? yes : no).push_back(n);
      }
      if ((yes.empty() || plan_within(yes, depth - 1)) &&
          (no.empty() || plan_within(no, depth - 1))) {
        found = true;
        break;
      }
    }
    memo_[key] = found;
    return found;
  }

 private:
  const GroundTask& t_;
  std::unordered_map<std::string, bool> memo_;
};

// Seeded random contingent tasks: unknown atoms (some in a oneof), actions with random
// preconditions and conditional effects, sensing actions. Every plan found must pass the
// validator exhaustively; every "no plan exists" must survive the naive depth-8 search; both
// outcomes must occur.
TEST(BeliefSearchTest, RandomTasksPlansPassTheValidator) {
  std::mt19937_64 rng(20261217);
  int solved = 0, unsolvable = 0, naive_agrees = 0;
  for (int round = 0; round < 200; ++round) {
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
    kvp::test::TempDir files("belief_search_rnd" + std::to_string(round));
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
      // The naive search must be able to say yes, or its "no" below would mean nothing.
      std::vector<State> b0;
      InitialStates(*task).enumerate(1000, [&](const State& w) {
        b0.push_back(w);
        return true;
      });
      naive_agrees += Naive(*task).plan_within(b0, 8) ? 1 : 0;
    } else if (r.status == BeliefStatus::kUnsolvable) {
      ++unsolvable;
      // No plan of up to 8 steps either (checked independently).
      std::vector<State> b0;
      InitialStates(*task).enumerate(1000, [&](const State& w) {
        b0.push_back(w);
        return true;
      });
      EXPECT_FALSE(Naive(*task).plan_within(b0, 8)) << "belief_search claims no plan";
    }
  }
  EXPECT_GT(solved, 5);
  EXPECT_GT(unsolvable, 0);
  EXPECT_GT(naive_agrees, 0);
  std::printf("random tasks: %d solved (%d confirmed by the naive search), %d unsolvable\n", solved,
              naive_agrees, unsolvable);
}

// A stopped search proves nothing: with the cancel flag set, the unsolvable switches are a
// limit, not "unsolvable".
TEST(BeliefSearchTest, CancelledIsALimitNeverAProof) {
  const auto [domain, problem] = switches(4, false);
  kvp::test::TempDir files("belief_search_cancel");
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
