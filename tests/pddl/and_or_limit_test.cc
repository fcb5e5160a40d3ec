// The AND-OR search's bound on re-searches from one state is a limit, never a proof. Before
// the fix, reaching the bound returned "no plan" without the limit flag, so solve_pddl said
// "unsolvable" on problems that have plans.
//
// Traps: n sensors, each usable once (sensing kills the robot); a trap's "good" outcome
// finishes at once, its other outcome is a dead end. The short way therefore always fails
// on one branch, and every failure costs the AND-OR search one re-search from the initial
// state. A safe route of `steps` walks also finishes (it is longer, so the heuristic tries
// the traps first); without it no plan exists. Sizes and names are seeded random.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "knowledge/pddl/solve.h"
#include "temp_dir.h"

namespace kvp::pddl {
namespace {

struct Traps {
  std::string domain, problem;
};

// `safe`: whether the safe route reaches the goal (else no plan exists).
Traps traps(int n, int steps, bool safe, std::mt19937_64& rng) {
  const std::string tag = std::to_string(rng() % 100000);
  Traps t;
  t.domain = std::string(
                 "(define (domain traps) (:types trap step)\n"
                 " (:predicates (alive) (good ?t - trap) (done) (at-step ?s - step)\n"
                 "   (next ?a ?b - step) (last ?s - step))\n"
                 " (:action sense :parameters (?t - trap) :precondition (alive)\n"
                 "   :effect (not (alive)) :observe (good ?t))\n"
                 " (:action finish :parameters (?t - trap) :precondition (good ?t)\n"
                 "   :effect (done))\n"
                 " (:action walk :parameters (?a ?b - step)\n"
                 "   :precondition (and (alive) (at-step ?a) (next ?a ?b))\n"
                 "   :effect (and (not (at-step ?a)) (at-step ?b)))\n") +
             (safe ? " (:action arrive :parameters (?s - step)\n"
                     "   :precondition (and (at-step ?s) (last ?s)) :effect (done))\n"
                   : "") +
             ")\n";
  std::string objects, init = "(alive) (at-step s" + tag + "-0) ";
  for (int i = 0; i < n; ++i) {
    objects += "t" + tag + "-" + std::to_string(i) + " ";
    init += "(unknown (good t" + tag + "-" + std::to_string(i) + ")) ";
  }
  objects += "- trap ";
  for (int j = 0; j <= steps; ++j) {
    objects += "s" + tag + "-" + std::to_string(j) + " ";
    if (j > 0)
      init += "(next s" + tag + "-" + std::to_string(j - 1) + " s" + tag + "-" + std::to_string(j) +
              ") ";
  }
  init += "(last s" + tag + "-" + std::to_string(steps) + ")";
  t.problem = "(define (problem traps-" + tag + ") (:domain traps)\n (:objects " + objects +
              "- step)\n (:init " + init + ")\n (:goal (done)))\n";
  return t;
}

TEST(AndOrLimitTest, TheAttemptBoundIsALimitNeverAProof) {
  std::mt19937_64 rng(1616);
  for (int round = 0; round < 6; ++round) {
    const int n = std::uniform_int_distribution<int>(3, 12)(rng);
    const int steps = std::uniform_int_distribution<int>(3, 5)(rng);
    for (bool safe : {true, false}) {
      const Traps t = traps(n, steps, safe, rng);
      kvp::test::TempDir files("and_or_limit_r" + std::to_string(round) + (safe ? "s" : "u"));
      const std::string d = files.write("d.pddl", t.domain);
      const std::string p = files.write("p.pddl", t.problem);
      SCOPED_TRACE("n " + std::to_string(n) + " steps " + std::to_string(steps) +
                   (safe ? " safe" : " no safe route") + "\n" + t.problem);

      // Fewer re-searches than traps: the search gives up before it has tried them all.
      PddlSolveOptions few;
      few.time_limit_s = 30;
      few.and_or_attempts = std::uniform_int_distribution<int>(1, n - 1)(rng);
      auto s = solve_pddl(d, p, few);
      ASSERT_TRUE(s.has_value()) << s.error().to_string();
      ASSERT_TRUE(s->incomplete.empty()) << s->incomplete[0];
      EXPECT_EQ(s->status, PddlStatus::kLimit) << s->reason;
      EXPECT_NE(s->reason.find("AND-OR attempt limit reached"), std::string::npos) << s->reason;
      EXPECT_EQ(s->reason.find("no contingent plan exists"), std::string::npos) << s->reason;

      // With the default bound the same search finishes: a validated plan, or (no safe
      // route, exact translation) a proof.
      PddlSolveOptions dflt;
      dflt.time_limit_s = 30;
      auto full = solve_pddl(d, p, dflt);
      ASSERT_TRUE(full.has_value()) << full.error().to_string();
      if (safe) {
        EXPECT_EQ(full->status, PddlStatus::kSolved) << full->reason;
        ASSERT_TRUE(full->validation.has_value());
        EXPECT_TRUE(full->validation->valid);
      } else {
        EXPECT_EQ(full->status, PddlStatus::kUnsolvable) << full->reason;
      }
    }
  }
}

}  // namespace
}  // namespace kvp::pddl
