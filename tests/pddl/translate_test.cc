// Translation onto the knowledge level, checked through the knowledge layer's own semantics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/semantics.h"
#include "knowledge/state.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;
using test::data;
using test::ground_files;

GroundTask ground_text(const std::string& d, const std::string& p) {
  auto input = load_pddl_text(d, "d.pddl", p, "p.pddl");
  EXPECT_TRUE(input.has_value()) << input.error().to_string();
  auto task = ground(*input);
  EXPECT_TRUE(task.has_value());
  return *task;
}

// Knowledge action id of the ground action `name args`.
kn::ActionId action_id(const GroundTask& g, const Translation& t, const std::string& name,
                       const std::vector<std::string>& args) {
  const auto index = g.find_action(name, args);
  EXPECT_TRUE(index.has_value()) << name;
  for (std::size_t i = 0; i < t.source_action.size(); ++i) {
    if (t.source_action[i] == *index) return static_cast<kn::ActionId>(i);
  }
  ADD_FAILURE() << "no knowledge action for " << name;
  return 0;
}

kn::AtomId atom_id(const GroundTask& g, const std::string& name) {
  const auto a = g.find_atom(name);
  EXPECT_TRUE(a.has_value()) << name;
  return *a;  // the translation keeps atom ids
}

TEST(TranslateTest, OneofBecomesKxAndObservationResolvesIt) {
  const GroundTask g = ground_files("bombs_domain.pddl", "bombs_problem.pddl");
  auto t = to_knowledge_task(g);
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  const kn::Task& task = t->task;
  ASSERT_EQ(task.kx_sets().size(), 1u);
  EXPECT_EQ(task.kx_sets()[0].literals.size(), 3u);
  EXPECT_TRUE(t->notes.empty());
  const kn::AtomId in1 = atom_id(g, "(in p1 b)"), in2 = atom_id(g, "(in p2 b)"),
                   in3 = atom_id(g, "(in p3 b)");
  kn::KnowledgeState s = task.initial_state();
  EXPECT_EQ(s.kf(in1), kn::Truth::kUnknown);
  EXPECT_EQ(s.kf(atom_id(g, "(nclog t)")), kn::Truth::kTrue);
  EXPECT_EQ(s.kf(atom_id(g, "(defused b)")), kn::Truth::kFalse);  // closed world for known atoms
  const kn::ActionId dunk3 = action_id(g, *t, "dunk", {"p3", "b", "t"});
  EXPECT_FALSE(kn::applicable(task, dunk3, s, nullptr));
  // sense p1 -> false, sense p2 -> false: Kx inference makes (in p3 b) known.
  s = kn::apply(task, action_id(g, *t, "sense", {"p1", "b"}), s, nullptr);
  ASSERT_TRUE(kn::can_branch(s, in1));
  auto no1 = kn::branch(task, s, in1, false);
  ASSERT_TRUE(no1.has_value());
  auto s2 = kn::apply(task, action_id(g, *t, "sense", {"p2", "b"}), *no1, nullptr);
  auto no2 = kn::branch(task, s2, in2, false);
  ASSERT_TRUE(no2.has_value());
  EXPECT_EQ(no2->kf(in3), kn::Truth::kTrue);
  ASSERT_TRUE(kn::applicable(task, dunk3, *no2, nullptr));
  EXPECT_TRUE(kn::goal_holds(task, kn::apply(task, dunk3, *no2, nullptr), nullptr));
}

TEST(TranslateTest, ConditionalEffectOnUnknownConditionIsApproximatedOrRejected) {
  const GroundTask g = ground_files("sense_domain.pddl", "sense_problem.pddl");
  auto t = to_knowledge_task(g);
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  ASSERT_EQ(t->notes.size(), 1u);
  EXPECT_NE(t->notes[0].find("knowledge loss"), std::string::npos);
  const kn::Task& task = t->task;
  const kn::AtomId lit = atom_id(g, "(lit left)");
  const kn::KnowledgeState s0 = task.initial_state();
  EXPECT_EQ(s0.kf(lit), kn::Truth::kFalse);
  // switch-on with (door-open) unknown: (lit left) may or may not become true -> unknown.
  const kn::KnowledgeState s1 =
      kn::apply(task, action_id(g, *t, "switch-on", {"left"}), s0, nullptr);
  EXPECT_EQ(s1.kf(lit), kn::Truth::kUnknown);
  // After sensing the door open, the same action makes (lit left) known true.
  const kn::AtomId door = atom_id(g, "(door-open)");
  auto open = kn::branch(
      task, kn::apply(task, action_id(g, *t, "sense-door", {"left"}), s0, nullptr), door, true);
  ASSERT_TRUE(open.has_value());
  EXPECT_EQ(kn::apply(task, action_id(g, *t, "switch-on", {"left"}), *open, nullptr).kf(lit),
            kn::Truth::kTrue);
  auto closed = kn::branch(
      task, kn::apply(task, action_id(g, *t, "sense-door", {"left"}), s0, nullptr), door, false);
  ASSERT_TRUE(closed.has_value());
  EXPECT_EQ(kn::apply(task, action_id(g, *t, "switch-on", {"left"}), *closed, nullptr).kf(lit),
            kn::Truth::kFalse);

  TranslateOptions strict;
  strict.uncertain_effects = TranslateOptions::UncertainEffects::kReject;
  auto rejected = to_knowledge_task(g, strict);
  ASSERT_FALSE(rejected.has_value());
  EXPECT_NE(rejected.error().message.find("(switch-on left)"), std::string::npos)
      << rejected.error().to_string();
}

TEST(TranslateTest, ConditionDecidedByPreconditionOrKnownAtomsIsExact) {
  // medpks-style: the condition repeats the precondition; elog-style: the condition is on a
  // fluent that is always known. Neither needs an approximation.
  const std::string d =
      "(define (domain d) (:predicates (ill) (cured) (loaded) (there))"
      " (:action medicate :precondition (ill) :effect (when (ill) (cured)))"
      " (:action load :effect (loaded))"
      " (:action unload :effect (when (loaded) (and (not (loaded)) (there)))))";
  const std::string p =
      "(define (problem q) (:domain d) (:init (unknown (ill)))"
      " (:goal (and (cured) (there))))";
  const GroundTask g = ground_text(d, p);
  TranslateOptions strict;
  strict.uncertain_effects = TranslateOptions::UncertainEffects::kReject;
  auto t = to_knowledge_task(g, strict);
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  EXPECT_TRUE(t->notes.empty());
}

TEST(TranslateTest, ClausesAsKxAreExactOthersRejectedOrWeakened) {
  const GroundTask g = ground_files("trap_domain.pddl", "clauses_problem.pddl");
  auto t = to_knowledge_task(g);
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  ASSERT_EQ(t->task.kx_sets().size(), 1u);  // (or a b) + (or -a -b) = Kx(a, b)
  EXPECT_NE(t->notes[0].find("1 as Kx sets"), std::string::npos) << t->notes[0];

  const std::string d =
      "(define (domain d) (:predicates (p) (q) (r) (done))"
      " (:action a :precondition (p) :effect (done)))";
  const std::string p =
      "(define (problem x) (:domain d)\n"
      "  (:init (or (p) (q) (r)))\n"
      "  (:goal (done)))";
  const GroundTask g2 = ground_text(d, p);
  TranslateOptions strict;
  strict.clauses = TranslateOptions::Clauses::kReject;
  auto rejected = to_knowledge_task(g2, strict);
  ASSERT_FALSE(rejected.has_value());
  EXPECT_EQ(rejected.error().where.line, 2);
  EXPECT_EQ(rejected.error().where.column, 10);
  EXPECT_NE(rejected.error().message.find("(or (p) (q) (r))"), std::string::npos);
  // By default a clause over static atoms is kept: one inference action per literal, plus one
  // ex-falso action (all three known false: no world state, the goal is declared known).
  auto kept = to_knowledge_task(g2);
  ASSERT_TRUE(kept.has_value()) << kept.error().to_string();
  EXPECT_EQ(kept->task.actions().size(), g2.actions.size() + 4);
  EXPECT_EQ(
      std::count(kept->source_action.begin(), kept->source_action.end(), Translation::kNoSource),
      4);
  TranslateOptions no_ex_falso;
  no_ex_falso.ex_falso = false;
  auto plain = to_knowledge_task(g2, no_ex_falso);
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(plain->task.actions().size(), g2.actions.size() + 3);
  EXPECT_NE(kept->notes.back().find("kept as constraints"), std::string::npos);
  // Over an atom an action changes, the clause is rejected by default, dropped when weakened.
  const std::string d3 =
      "(define (domain d) (:predicates (p) (q) (r) (done))"
      " (:action a :precondition (p) :effect (and (done) (not (q)))))";
  const GroundTask g3 = ground_text(d3, p);
  auto fluent = to_knowledge_task(g3);
  ASSERT_FALSE(fluent.has_value());
  EXPECT_EQ(fluent.error().where.line, 2);
  EXPECT_NE(fluent.error().message.find("atoms that actions change"), std::string::npos);
  TranslateOptions weaken;
  weaken.clauses = TranslateOptions::Clauses::kWeaken;
  auto weak = to_knowledge_task(g3, weaken);
  ASSERT_TRUE(weak.has_value());
  ASSERT_FALSE(weak->notes.empty());
  EXPECT_NE(weak->notes.back().find("dropped"), std::string::npos);
}

TEST(TranslateTest, ClausesArePropagatedOverKnownInitialLiterals) {
  const std::string d =
      "(define (domain d) (:predicates (p) (q) (r) (s) (done))"
      " (:action a :precondition (and (p) (r)) :effect (done)))";
  // (s) is known true: (or p (not s)) fixes p, (or q s r) is satisfied; (or (not s)) is false
  // in every initial state.
  const std::string p =
      "(define (problem x) (:domain d)\n"
      "  (:init (s) (or (p) (not (s))) (or (q) (s) (r)) (unknown (r)))\n"
      "  (:goal (done)))";
  auto t = to_knowledge_task(ground_text(d, p));
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  EXPECT_NE(t->notes[0].find("1 fixed a literal, 1 already satisfied"), std::string::npos)
      << t->notes[0];
  const auto& kf = t->task.initial().kf_atoms;
  const kn::AtomId pa = t->atom_of[static_cast<std::size_t>(*ground_text(d, p).find_atom("(p)"))];
  EXPECT_NE(std::find(kf.begin(), kf.end(), std::make_pair(pa, true)), kf.end());
  const std::string bad =
      "(define (problem x) (:domain d)\n"
      "  (:init (s) (or (not (s))))\n"
      "  (:goal (done)))";
  auto contradiction = to_knowledge_task(ground_text(d, bad));
  ASSERT_FALSE(contradiction.has_value());
  EXPECT_EQ(contradiction.error().where.line, 2);
  EXPECT_EQ(contradiction.error().where.column, 14);
  EXPECT_NE(contradiction.error().message.find("false in every initial state"), std::string::npos)
      << contradiction.error().message;
}

TEST(TranslateTest, DisjunctivePreconditionIsRejected) {
  const std::string d =
      "(define (domain d) (:predicates (p) (q) (done))"
      " (:action a :precondition (or (p) (q)) :effect (done)))";
  const std::string p =
      "(define (problem x) (:domain d) (:init (unknown (p)) (unknown (q)))"
      " (:goal (done)))";
  auto t = to_knowledge_task(ground_text(d, p));
  ASSERT_FALSE(t.has_value());
  EXPECT_NE(t.error().message.find("precondition of (a) is not a conjunction"), std::string::npos);
  EXPECT_EQ(t.error().where.line, 1);  // the (:action of the schema, in the domain
  EXPECT_EQ(t.error().where.column, 49);
}

TEST(TranslateTest, EverySuiteInstanceTranslatesOrIsRejectedWithAReason) {
  const std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg";
  if (!std::filesystem::exists(dir + "/instances.tsv")) GTEST_SKIP() << "suite not found";
  std::ifstream in(dir + "/instances.tsv");
  std::string line;
  std::getline(in, line);
  int translated = 0, rejected = 0;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string suite, family, name, dom, prob;
    for (std::string* field : {&suite, &family, &name, &dom, &prob}) std::getline(f, *field, '\t');
    auto input = load_pddl(dir + "/" + dom, dir + "/" + prob);
    if (!input) continue;  // ms-05, covered by the suite test
    auto g = ground(*input);
    ASSERT_TRUE(g.has_value()) << name;
    auto t = to_knowledge_task(*g);
    if (family == "wumpus") {
      // General clauses (or (not (safe x)) (not (wumpus-at x))) ...: beyond PKS, rejected when
      // asked to; by default kept as static constraints (inference actions).
      TranslateOptions strict;
      strict.clauses = TranslateOptions::Clauses::kReject;
      auto r = to_knowledge_task(*g, strict);
      ASSERT_FALSE(r.has_value()) << name;
      EXPECT_NE(r.error().message.find("general disjunctions"), std::string::npos);
      EXPECT_GT(r.error().where.line, 0);
      ASSERT_TRUE(t.has_value()) << name << ": " << t.error().to_string();
      EXPECT_GT(t->task.actions().size(), g->actions.size());
      ++rejected;
    } else {
      ASSERT_TRUE(t.has_value()) << name << ": " << t.error().to_string();
      // Actions without any effect on knowledge are left out; the others keep their source.
      EXPECT_LE(t->task.actions().size(), g->actions.size());
      ASSERT_EQ(t->source_action.size(), t->task.actions().size());
      for (std::size_t i = 0; i < t->source_action.size(); ++i) {
        ASSERT_NE(t->source_action[i], Translation::kNoSource) << name;
        EXPECT_EQ(t->task.actions()[i].name, g->actions[t->source_action[i]].name) << name;
      }
      ++translated;
    }
  }
  EXPECT_EQ(translated, 73);
  EXPECT_EQ(rejected, 6);  // with kReject; propagated by default
}

}  // namespace
}  // namespace kvp::pddl
