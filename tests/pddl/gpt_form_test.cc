// The GPT / K-replanner / PO-PRP sensing form (`:sensor`, `invariant`, `at-most-one`) gives
// the same task as the CLG form (`:observe`, `oneof`) it was generated from
// (data/gpt/make_gpt_forms.py), and is solved exactly as the CLG form: same ground actions,
// same knowledge task, same plan.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/translate.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

struct Pair {
  const char* family;
  const char* instance;
};

std::string clg(const Pair& p, const char* file) {
  return std::string(KVP_SHARED_DATA) + "/contingent-clg/" + p.family + "/" + p.instance + "/" +
         file;
}
std::string gpt(const Pair& p, const char* file) {
  return test::data(std::string("gpt/") + p.instance + "/" + file);
}

std::string formula_text(const GroundTask& t, const GroundFormula& f) {
  switch (f.kind) {
    case GroundFormula::Kind::kTrue:
      return "true";
    case GroundFormula::Kind::kFalse:
      return "false";
    case GroundFormula::Kind::kLiteral:
      return (f.literal.positive ? "" : "!") +
             t.atom_names[static_cast<std::size_t>(f.literal.atom)];
    case GroundFormula::Kind::kAnd:
    case GroundFormula::Kind::kOr: {
      std::string s = f.kind == GroundFormula::Kind::kAnd ? "and(" : "or(";
      for (const GroundFormula& c : f.children) s += formula_text(t, c) + " ";
      return s + ")";
    }
  }
  return "?";
}

std::string action_text(const GroundTask& t, const GroundAction& a) {
  std::string s = a.label() + " pre " + formula_text(t, a.precondition);
  for (const GroundEffect& e : a.effects) {
    s += " eff[" + formula_text(t, e.condition);
    for (int x : e.add) s += " +" + t.atom_names[static_cast<std::size_t>(x)];
    for (int x : e.del) s += " -" + t.atom_names[static_cast<std::size_t>(x)];
    s += "]";
  }
  if (a.observe) s += " observe " + t.atom_names[static_cast<std::size_t>(*a.observe)];
  return s;
}

class GptFormTest : public ::testing::TestWithParam<Pair> {};

TEST_P(GptFormTest, SameGroundActionsAndKnowledgeTask) {
  const Pair& p = GetParam();
  if (!std::filesystem::exists(clg(p, "d.pddl")))
    GTEST_SKIP() << "no CLG suite: " << clg(p, "d.pddl");
  auto a = load_pddl(clg(p, "d.pddl"), clg(p, "p.pddl"));
  auto b = load_pddl(gpt(p, "d.pddl"), gpt(p, "p.pddl"));
  ASSERT_TRUE(a.has_value()) << a.error().to_string();
  ASSERT_TRUE(b.has_value()) << b.error().to_string();
  auto ta = ground(*a);
  auto tb = ground(*b);
  ASSERT_TRUE(ta.has_value() && tb.has_value());
  EXPECT_EQ(ta->atom_names, tb->atom_names);
  ASSERT_EQ(ta->actions.size(), tb->actions.size());
  for (std::size_t i = 0; i < ta->actions.size(); ++i) {
    ASSERT_EQ(action_text(*ta, ta->actions[i]), action_text(*tb, tb->actions[i])) << i;
  }
  EXPECT_EQ(ta->init_true, tb->init_true);
  EXPECT_EQ(ta->unknown, tb->unknown);
  // CLG's oneofs arrive as clauses in the GPT form (at least one + pairwise at most one)...
  EXPECT_FALSE(ta->oneof.empty());
  EXPECT_TRUE(tb->oneof.empty());
  EXPECT_FALSE(tb->clauses.empty());
  // ... and the translation turns them into the same Kx sets: the same knowledge task.
  auto ka = to_knowledge_task(*ta);
  auto kb = to_knowledge_task(*tb);
  ASSERT_TRUE(ka.has_value() && kb.has_value());
  const auto& x = ka->task;
  const auto& y = kb->task;
  ASSERT_EQ(x.num_atoms(), y.num_atoms());
  for (int i = 0; i < x.num_atoms(); ++i) EXPECT_EQ(x.atom_name(i), y.atom_name(i));
  ASSERT_EQ(x.actions().size(), y.actions().size());
  for (std::size_t i = 0; i < x.actions().size(); ++i) {
    EXPECT_EQ(x.action_name(static_cast<int>(i)), y.action_name(static_cast<int>(i)));
  }
  ASSERT_EQ(x.kx_sets().size(), y.kx_sets().size());
  for (std::size_t i = 0; i < x.kx_sets().size(); ++i) {
    EXPECT_EQ(x.kx_sets()[i].literals, y.kx_sets()[i].literals) << i;
  }
  EXPECT_EQ(ka->incomplete, kb->incomplete);
}

TEST_P(GptFormTest, SolvedExactlyAsTheClgForm) {
  const Pair& p = GetParam();
  if (!std::filesystem::exists(clg(p, "d.pddl")))
    GTEST_SKIP() << "no CLG suite: " << clg(p, "d.pddl");
  PddlSolveOptions opt;
  opt.time_limit_s = 60;
  auto a = solve_pddl(clg(p, "d.pddl"), clg(p, "p.pddl"), opt);
  auto b = solve_pddl(gpt(p, "d.pddl"), gpt(p, "p.pddl"), opt);
  ASSERT_TRUE(a.has_value() && b.has_value());
  ASSERT_EQ(a->status, PddlStatus::kSolved) << a->reason;
  ASSERT_EQ(b->status, PddlStatus::kSolved) << b->reason;
  EXPECT_EQ(a->expanded, b->expanded);
  EXPECT_EQ(a->task.knowledge_actions, b->task.knowledge_actions);
  const auto ja = nlohmann::json::parse(to_json(*a));
  const auto jb = nlohmann::json::parse(to_json(*b));
  EXPECT_EQ(ja["plan"], jb["plan"]);
  EXPECT_TRUE(b->validation && b->validation->valid);
}

INSTANTIATE_TEST_SUITE_P(ClgSuite, GptFormTest,
                         ::testing::Values(Pair{"doors", "doors5"}, Pair{"doors", "doors7"},
                                           Pair{"colorballs", "colorballs-02-2"},
                                           Pair{"colorballs", "colorballs-02-3"},
                                           Pair{"colorballs", "colorballs-03-1"}),
                         [](const auto& info) {
                           std::string n = info.param.instance;
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

// The GPT init groups on their own: each is read as the CLG element it stands for.
TEST(GptFormTest, InitGroupsAndMultiAtomSensors) {
  const std::string domain =
      "(define (domain g) (:predicates (a) (b) (c) (at))\n"
      " (:sensor look :condition (at) :sensed (a) (b))\n"
      " (:action go :effect (at)))\n";
  const std::string problem =
      "(define (problem g1) (:domain g)\n"
      " (:init (invariant (a) (b)) (at-most-one (a) (b) (c)) (exactly-one (b) (c)))\n"
      " (:goal (at)))\n";
  auto in = load_pddl_text(domain, "d.pddl", problem, "p.pddl");
  ASSERT_TRUE(in.has_value()) << in.error().to_string();
  ASSERT_EQ(in->domain.actions.size(), 3u);
  EXPECT_EQ(in->domain.actions[0].name, "look-1");
  EXPECT_EQ(in->domain.actions[1].name, "look-2");
  ASSERT_TRUE(in->domain.actions[1].observe.has_value());
  EXPECT_EQ(in->domain.actions[1].observe->predicate, "b");
  const auto& init = in->problem.init;
  ASSERT_EQ(init.size(), 1u + 3u + 1u);  // or; three binary clauses; oneof
  EXPECT_EQ(init[0].kind, InitElement::Kind::kOr);
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(init[i].kind, InitElement::Kind::kOr);
    ASSERT_EQ(init[i].literals.size(), 2u);
    EXPECT_FALSE(init[i].literals[0].positive);
    EXPECT_FALSE(init[i].literals[1].positive);
  }
  EXPECT_EQ(init[4].kind, InitElement::Kind::kOneOf);
}

}  // namespace
}  // namespace kvp::pddl
