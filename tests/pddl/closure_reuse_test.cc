// Sub-plan reuse in tasks with automatic actions (the wumpus inference as a closure,
// PlannerOptions::reuse_with_closure), and the heuristic that keeps known static atoms known
// (PlannerOptions::monotone_knowledge, FFHeuristic::set_monotone_atoms).
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "knowledge/extern_oracle.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/plan_shortcut.h"
#include "knowledge/planner.h"
#include "knowledge/relaxation.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;

std::string wumpus(const std::string& instance, const std::string& file) {
  return std::string(KVP_SHARED_DATA) + "/contingent-clg/wumpus/" + instance + "/" + file;
}

kn::PlanResult plan_wumpus05(bool reuse_with_closure, bool regress_closure = true) {
  const Translation t =
      test::translate_files(wumpus("wumpus05", "d.pddl"), wumpus("wumpus05", "p.pddl"));
  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::PlannerOptions popt;
  popt.time_limit_s = 30;
  popt.reuse_with_closure = reuse_with_closure;
  popt.regress_closure = regress_closure;
  return kn::plan(t.task, oracle, popt);
}

int branch_points(const kn::PlanTree& plan) {
  int n = 0;
  for (const auto& node : plan.nodes()) n += node.kind == kn::PlanNode::Kind::kBranch ? 1 : 0;
  return n;
}

// Before, reuse was off in any task with automatic actions: every search after a bad outcome
// walked back from the start.
TEST(ClosureReuse, Wumpus05ReusesSubPlansUnderTheClosure) {
  if (!std::filesystem::exists(wumpus("wumpus05", "p.pddl"))) GTEST_SKIP() << "no CLG suite";
  const kn::PlanResult with = plan_wumpus05(true);
  ASSERT_EQ(with.status, kn::PlanStatus::kSolved) << with.reason;
  EXPECT_GT(with.stats.reused, 0);
  const kn::PlanResult without = plan_wumpus05(false);
  ASSERT_EQ(without.status, kn::PlanStatus::kSolved) << without.reason;
  EXPECT_EQ(without.stats.reused, 0);
}

// "safe p2-3", learnt by inference after a stench or breeze outcome, used to be regressed
// unchanged to the branch, where it is not known yet: the branch node and every node before it
// had no reuse condition, so sub-plans were shared only after the last observation. Regressed
// into the premises of the rules that derived it, the branches after both outcomes of an
// earlier observation meet again.
TEST(ClosureReuse, Wumpus05SharesBranchesWhenConditionsAreRegressedThroughTheClosure) {
  if (!std::filesystem::exists(wumpus("wumpus05", "p.pddl"))) GTEST_SKIP() << "no CLG suite";
  const kn::PlanResult with = plan_wumpus05(true, true);
  ASSERT_EQ(with.status, kn::PlanStatus::kSolved) << with.reason;
  const kn::PlanResult without = plan_wumpus05(true, false);
  ASSERT_EQ(without.status, kn::PlanStatus::kSolved) << without.reason;
  EXPECT_LT(branch_points(with.plan), branch_points(without.plan));
  EXPECT_LT(with.plan.nodes().size(), without.plan.nodes().size());
  EXPECT_LT(with.stats.expanded, without.stats.expanded);
}

// The reused sub-plans must work from the states they are reused in: the independent
// validator checks every initial world state of wumpus07 (about 1.5 s of search).
TEST(ClosureReuse, Wumpus07PlanWithReuseIsValidInEveryInitialState) {
  if (!std::filesystem::exists(wumpus("wumpus07", "p.pddl"))) GTEST_SKIP() << "no CLG suite";
  PddlSolveOptions opt;
  opt.time_limit_s = 60;
  auto s = solve_pddl(wumpus("wumpus07", "d.pddl"), wumpus("wumpus07", "p.pddl"), opt);
  ASSERT_TRUE(s.has_value()) << s.error().to_string();
  ASSERT_EQ(s->status, PddlStatus::kSolved) << s->reason;
  EXPECT_GT(s->reused, 0);
  ASSERT_TRUE(s->validation.has_value());
  EXPECT_TRUE(s->validation->valid);
  EXPECT_TRUE(s->validation->exhaustive);
}

std::optional<kn::AtomId> door_atom(const kn::Task& task) {
  for (kn::AtomId a = 0; a < task.num_atoms(); ++a)
    if (task.atom_name(a).find("door-open") != std::string::npos) return a;
  return std::nullopt;
}

// The door of the corridor (sense_domain.pddl) is static: once known open it stays open. The
// plain relaxation still reaches "known closed" by sensing it again and branching.
TEST(ClosureReuse, AKnownStaticAtomKeepsItsValueInTheHeuristic) {
  const Translation t =
      test::translate_files(test::data("sense_domain.pddl"), test::data("sense_problem.pddl"));
  const kn::Task& task = t.task;
  const std::optional<kn::AtomId> door = door_atom(task);
  ASSERT_TRUE(door.has_value());
  kn::KnowledgeState s = task.initial_state();
  s.set_kf(*door, kn::Truth::kTrue);
  const kn::RelaxedTask relaxed(task);
  const std::vector<int> closed{relaxed.fact(kn::Condition::k_not(*door))};
  const std::vector<int> open{relaxed.fact(kn::Condition::k(*door))};
  ASSERT_GE(closed[0], 0);
  kn::FFHeuristic plain(relaxed);
  EXPECT_NE(plain.evaluate(s, closed, nullptr), kn::FFHeuristic::kInfinity);
  kn::FFHeuristic monotone(relaxed);
  std::vector<char> marked(static_cast<std::size_t>(task.num_atoms()), 0);
  marked[static_cast<std::size_t>(*door)] = 1;
  monotone.set_monotone_atoms(marked);
  EXPECT_EQ(monotone.evaluate(s, closed, nullptr), kn::FFHeuristic::kInfinity);
  EXPECT_EQ(monotone.evaluate(s, open, nullptr), 0);
  // Unknown, both values stay reachable.
  EXPECT_NE(monotone.evaluate(task.initial_state(), closed, nullptr), kn::FFHeuristic::kInfinity);
}

// The same door with set_unforgotten_atoms: no effect deletes its knowledge, so from a state
// that knows it open, observing it again cannot make it known closed (the branch operator is
// left out there); from the initial state, where it is unknown, both values stay reachable.
TEST(ClosureReuse, AKnownAtomNoStepForgetsIsNotObservedAgainInTheHeuristic) {
  const Translation t =
      test::translate_files(test::data("sense_domain.pddl"), test::data("sense_problem.pddl"));
  const kn::Task& task = t.task;
  const std::optional<kn::AtomId> door = door_atom(task);
  ASSERT_TRUE(door.has_value());
  const kn::RelaxedTask relaxed(task);
  const std::vector<int> closed{relaxed.fact(kn::Condition::k_not(*door))};
  ASSERT_GE(closed[0], 0);
  kn::KnowledgeState s = task.initial_state();
  s.set_kf(*door, kn::Truth::kTrue);
  kn::FFHeuristic skipping(relaxed);
  std::vector<char> marked(static_cast<std::size_t>(task.num_atoms()), 0);
  marked[static_cast<std::size_t>(*door)] = 1;
  skipping.set_unforgotten_atoms(marked);
  EXPECT_EQ(skipping.evaluate(s, closed, nullptr), kn::FFHeuristic::kInfinity);
  EXPECT_NE(skipping.evaluate(task.initial_state(), closed, nullptr), kn::FFHeuristic::kInfinity);
  kn::FFHeuristic plain(relaxed);
  EXPECT_NE(plain.evaluate(s, closed, nullptr), kn::FFHeuristic::kInfinity);
}

// cloghuge: with re-observation in the relaxation ("sense package p1 at l12", a place it
// cannot be, as the cheapest way to its goal) the first search never left a plateau of h = 6
// (384137 states generated in 15 s); without it the plan is found and valid in every one of
// the 3125 initial states.
TEST(ClosureReuse, CloghugeIsSolvedOnlyWithoutReobservingKnownAtoms) {
  const std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg/clog/cloghuge/";
  if (!std::filesystem::exists(dir + "p.pddl")) GTEST_SKIP() << "no CLG suite";
  PddlSolveOptions opt;
  opt.time_limit_s = 60;
  opt.node_limit = 100'000;
  auto with = solve_pddl(dir + "d.pddl", dir + "p.pddl", opt);
  ASSERT_TRUE(with.has_value()) << with.error().to_string();
  ASSERT_EQ(with->status, PddlStatus::kSolved) << with->reason;
  ASSERT_TRUE(with->validation.has_value());
  EXPECT_TRUE(with->validation->valid);
  EXPECT_TRUE(with->validation->exhaustive);
  opt.skip_known_branches = false;
  auto without = solve_pddl(dir + "d.pddl", dir + "p.pddl", opt);
  ASSERT_TRUE(without.has_value()) << without.error().to_string();
  EXPECT_NE(without->status, PddlStatus::kSolved);
}

// Window shortcuts compare the states of the step function they are given (the planner's
// includes the closure): here a stand-in rule "smelling at x also tells the breeze there"
// makes the second observation redundant, which apply() alone does not see.
TEST(ClosureReuse, WindowShortcutsReplayThroughTheGivenStep) {
  if (!std::filesystem::exists(wumpus("wumpus05", "p.pddl"))) GTEST_SKIP() << "no CLG suite";
  const Translation t =
      test::translate_files(wumpus("wumpus05", "d.pddl"), wumpus("wumpus05", "p.pddl"));
  const kn::Task& task = t.task;
  auto find = [&](const std::string& name) {
    for (kn::ActionId a = 0; a < static_cast<kn::ActionId>(task.actions().size()); ++a)
      if (task.action_name(a) == name) return a;
    return kn::ActionId{-1};
  };
  auto atom = [&](const std::string& name) {
    for (kn::AtomId a = 0; a < task.num_atoms(); ++a)
      if (task.atom_name(a) == name) return a;
    return kn::AtomId{-1};
  };
  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::ExternCache ext(task, oracle);
  const kn::KnowledgeState init = task.initial_state();
  // Moves (breadth-first, at most 3) to a cell x where both stench and breeze are unknown,
  // then both observed.
  std::vector<kn::ActionId> run;
  kn::AtomId stench = -1, breeze = -1;
  std::vector<std::pair<kn::KnowledgeState, std::vector<kn::ActionId>>> layer{{init, {}}};
  for (int depth = 0; depth <= 3 && run.empty(); ++depth) {
    std::vector<std::pair<kn::KnowledgeState, std::vector<kn::ActionId>>> next;
    for (const auto& [st, moves] : layer) {
      for (kn::ActionId a = 0; a < static_cast<kn::ActionId>(task.actions().size()); ++a) {
        const std::string name = task.action_name(a);
        if (!kn::applicable(task, a, st, &ext)) continue;
        if (name.rfind("smell_wumpus(", 0) == 0 && run.empty()) {
          const std::string x = name.substr(13, name.size() - 14);
          const kn::ActionId feel = find("feel-breeze(" + x + ")");
          if (feel < 0 || !kn::applicable(task, feel, st, &ext)) continue;
          run = moves;
          run.push_back(a);
          run.push_back(feel);
          stench = atom("stench(" + x + ")");
          breeze = atom("breeze(" + x + ")");
        }
        if (name.rfind("move(", 0) == 0) {
          auto m = moves;
          m.push_back(a);
          next.emplace_back(kn::apply(task, a, st, &ext), std::move(m));
        }
      }
    }
    layer = std::move(next);
  }
  ASSERT_GE(run.size(), 2u);
  ASSERT_GE(stench, 0);
  ASSERT_GE(breeze, 0);
  const kn::KnowledgeState& start = init;
  const kn::StepFunction with_rule = [&](kn::ActionId a, const kn::KnowledgeState& s) {
    kn::KnowledgeState n = kn::apply(task, a, s, &ext);
    if (n.kw(stench)) n.set_kw(breeze, true);
    return n;
  };
  EXPECT_EQ(kn::shortcut_windows(task, start, run, &ext, 6, {}), run);
  const std::vector<kn::ActionId> without_feel(run.begin(), run.end() - 1);
  EXPECT_EQ(kn::shortcut_windows(task, start, run, &ext, 6, {}, nullptr, with_rule), without_feel);
}

// A task where regressing a !K query through a step but not through the closure would reuse a
// sub-plan that fails. q is observable; "K(!q) => K(w)" and "K(w), K(y) => K(x)" are
// automatic. For q true the plan is: observe, hq, a (K y), b (needs !K x): the goal. For q false
// the closure knows w, so after hnq and a it also knows x and b is inapplicable; e1, e2, d
// (needs K w) reach the goal instead. The node "a, b" holds its regressed condition there (!K x, K
// h) before the closure: it must not be reused.
struct ClosureTrap {
  kn::Task task;
  kn::AtomId q, w, x, y, h, g;
};

ClosureTrap closure_trap() {
  kn::TaskBuilder b;
  ClosureTrap t{};
  t.q = b.atom("q", {});
  t.w = b.atom("w", {});
  t.x = b.atom("x", {});
  t.y = b.atom("y", {});
  t.h = b.atom("h", {});
  t.g = b.atom("g", {});
  b.init_kw(t.q);
  auto action = [&](std::string name, std::vector<kn::Condition> pre,
                    std::vector<kn::Effect> effects, bool automatic) {
    kn::GroundAction a;
    a.name = std::move(name);
    a.pre = std::move(pre);
    a.effects = std::move(effects);
    a.automatic = automatic;
    if (automatic) a.cost = 0;
    b.add_action(std::move(a));
  };
  using C = kn::Condition;
  using E = kn::Effect;
  action("rule_w", {C::k_not(t.q), C::not_k(t.w)}, {E::add_kf(t.w)}, true);
  action("rule_x", {C::k(t.w), C::k(t.y), C::not_k(t.x)}, {E::add_kf(t.x)}, true);
  action("hq", {C::k(t.q)}, {E::add_kf(t.h)}, false);
  action("hnq", {C::k_not(t.q)}, {E::add_kf(t.h)}, false);
  action("a", {C::k(t.h)}, {E::add_kf(t.y)}, false);
  action("b", {C::k(t.y), C::not_k(t.x)}, {E::add_kf(t.g)}, false);
  // The way for q false is longer than a, b, so the search plans for q true first.
  const kn::AtomId z1 = b.atom("z1", {}), z2 = b.atom("z2", {});
  action("e1", {C::k(t.w)}, {E::add_kf(z1)}, false);
  action("e2", {C::k(z1)}, {E::add_kf(z2)}, false);
  action("d", {C::k(t.w), C::k(z2)}, {E::add_kf(t.g)}, false);
  b.add_goal(C::k(t.g));
  b.add_goal(C::k(t.h));
  t.task = std::move(b).build();
  return t;
}

// The closure by the task's own rules, as an executor would apply it.
void close_by_rules(const kn::Task& task, kn::KnowledgeState& s) {
  for (bool fired = true; fired;) {
    fired = false;
    for (kn::ActionId a = 0; a < static_cast<kn::ActionId>(task.actions().size()); ++a) {
      if (!task.actions()[a].automatic || !kn::applicable(task, a, s, nullptr)) continue;
      s = kn::apply(task, a, s, nullptr);
      fired = true;
    }
  }
}

// Runs the plan in the world where q has `value`; true when it reaches the goal.
bool runs_to_goal(const kn::Task& task, const kn::PlanTree& plan, kn::AtomId q, bool value) {
  kn::KnowledgeState s = task.initial_state();
  close_by_rules(task, s);
  for (int i = plan.root(), steps = 0; i >= 0 && steps < 100; ++steps) {
    const kn::PlanNode& n = plan.nodes()[static_cast<std::size_t>(i)];
    switch (n.kind) {
      case kn::PlanNode::Kind::kGoal:
        return kn::goal_holds(task, s, nullptr);
      case kn::PlanNode::Kind::kStep:
        if (!kn::applicable(task, n.action, s, nullptr)) return false;
        s = kn::apply(task, n.action, s, nullptr);
        close_by_rules(task, s);
        i = n.next;
        break;
      case kn::PlanNode::Kind::kBranch: {
        const bool v = n.atom == q ? value : s.kf(n.atom) == kn::Truth::kTrue;
        if (s.kf(n.atom) == kn::Truth::kUnknown) {
          auto o = kn::branch(task, s, n.atom, v);
          if (!o) return false;
          s = std::move(*o);
          close_by_rules(task, s);
        }
        i = v ? n.if_true : n.if_false;
        break;
      }
    }
  }
  return false;
}

TEST(ClosureReuse, ASubPlanWhosePreconditionTheClosureFalsifiesIsNotReused) {
  const ClosureTrap t = closure_trap();
  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::PlannerOptions popt;
  popt.time_limit_s = 10;
  popt.goal_agenda = false;
  const kn::PlanResult r = kn::plan(t.task, oracle, popt);
  ASSERT_EQ(r.status, kn::PlanStatus::kSolved) << r.reason;
  // The plan reuses the q-true sub-plan only where it works.
  EXPECT_TRUE(runs_to_goal(t.task, r.plan, t.q, true));
  EXPECT_TRUE(runs_to_goal(t.task, r.plan, t.q, false));
}

}  // namespace
}  // namespace kvp::pddl
