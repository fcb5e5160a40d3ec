// Structure of the parsed AST on the hand-written files.
#include <gtest/gtest.h>

#include "knowledge/pddl/load.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

using test::data;

TEST(ParserTest, ReadsSensingActionsAndConditionalEffects) {
  auto input = load_pddl(data("sense_domain.pddl"), data("sense_problem.pddl"));
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  const Domain& d = input->domain;
  EXPECT_EQ(d.name, "corridor");
  ASSERT_EQ(d.actions.size(), 4u);
  const Action& sense = d.actions[0];
  EXPECT_EQ(sense.name, "sense-door");
  ASSERT_TRUE(sense.observe.has_value());
  EXPECT_EQ(sense.observe->predicate, "door-open");
  EXPECT_FALSE(sense.effect.has_value());
  EXPECT_EQ(sense.where.line, 6);
  EXPECT_EQ(sense.where.column, 3);
  // (adj ?a ?b - room): both parameters typed by one '- room'.
  EXPECT_EQ(d.predicates[2].params[0].type, "room");
  EXPECT_EQ(d.predicates[2].params[1].type, "room");
  const Action& sw = d.actions[3];
  ASSERT_TRUE(sw.effect.has_value());
  EXPECT_EQ(sw.effect->kind, Effect::Kind::kWhen);
  EXPECT_EQ(sw.effect->condition.kind, Formula::Kind::kAtom);
  ASSERT_EQ(sw.effect->children.size(), 1u);
  EXPECT_EQ(sw.effect->children[0].literal.atom.predicate, "lit");
  const Problem& p = input->problem;
  ASSERT_EQ(p.init.size(), 3u);
  EXPECT_EQ(p.init[2].kind, InitElement::Kind::kUnknown);
  EXPECT_EQ(p.init[2].where.line, 4);
  EXPECT_TRUE(input->warnings.empty());
}

TEST(ParserTest, ReadsOneofOrAndNegativeInitLiterals) {
  auto input = load_pddl(data("trap_domain.pddl"), data("clauses_problem.pddl"));
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  const auto& init = input->problem.init;
  ASSERT_EQ(init.size(), 3u);
  EXPECT_EQ(init[0].kind, InitElement::Kind::kOr);
  EXPECT_EQ(init[1].kind, InitElement::Kind::kOr);
  ASSERT_EQ(init[1].literals.size(), 2u);
  EXPECT_FALSE(init[1].literals[0].positive);
  EXPECT_EQ(init[2].kind, InitElement::Kind::kUnknown);
}

TEST(ParserTest, NamesAreCaseInsensitiveAndDomainMismatchIsAWarning) {
  const std::string domain =
      "(define (domain D) (:predicates (P ?x)) (:action A :parameters (?X) :effect (p ?x)))";
  const std::string problem =
      "(define (problem q) (:domain other) (:objects O) (:init (P o))"
      " (:goal (p O)))";
  auto input = load_pddl_text(domain, "d", problem, "p");
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  EXPECT_EQ(input->domain.actions[0].name, "a");
  ASSERT_EQ(input->warnings.size(), 1u);
  EXPECT_EQ(input->warnings[0].where.line, 1);
  EXPECT_EQ(input->warnings[0].where.column, 30);
}

TEST(ParserTest, ClassicalStripsWithTypingAndConstants) {
  const std::string domain =
      "(define (domain blocks) (:requirements :strips :typing)\n"
      " (:types block - object table)\n"
      " (:constants t0 - table)\n"
      " (:predicates (on ?x - block ?y - object) (clear ?x - object))\n"
      " (:action move :parameters (?b - block ?from ?to - object)\n"
      "  :precondition (and (on ?b ?from) (clear ?b) (clear ?to) (not (= ?from ?to)))\n"
      "  :effect (and (on ?b ?to) (not (on ?b ?from)) (clear ?from) (not (clear ?to)))))";
  const std::string problem =
      "(define (problem p) (:domain blocks) (:objects a b - block)\n"
      " (:init (on a t0) (on b a) (clear b) (clear t0)) (:goal (and (on a b))))";
  auto input = load_pddl_text(domain, "d", problem, "p");
  ASSERT_TRUE(input.has_value()) << input.error().to_string();
  EXPECT_EQ(input->domain.constants[0].type, "table");
  EXPECT_EQ(input->domain.actions[0].params[2].type, "object");
  EXPECT_EQ(input->domain.actions[0].params[1].type, "object");
}

// Non-deterministic effects are FOND (or probabilistic) planning: the error says that this is
// out of scope, at the operator, instead of a bare "not allowed".
TEST(ParserTest, NonDeterministicEffectsAreOutOfScope) {
  for (const char* op : {"oneof", "probabilistic"}) {
    const std::string domain = std::string("(define (domain f) (:predicates (p) (q))\n") +
                               " (:action a :effect (and (p) (" + op + " (p) (q)))))\n";
    auto d = load_domain_text(domain, "d.pddl");
    ASSERT_FALSE(d.has_value()) << op;
    EXPECT_EQ(d.error().where.line, 2) << d.error().to_string();
    EXPECT_EQ(d.error().where.column, 31) << d.error().to_string();
    EXPECT_NE(d.error().message.find("FOND"), std::string::npos) << d.error().to_string();
    EXPECT_NE(d.error().message.find("out of scope"), std::string::npos) << d.error().to_string();
  }
}

}  // namespace
}  // namespace kvp::pddl
