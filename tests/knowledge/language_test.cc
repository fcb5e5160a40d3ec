// The PKS-style language: the paper's actions verbatim, the scenario domains, and diagnostics.
#include <gtest/gtest.h>

#include <string>

#include "knowledge/compile.h"
#include "knowledge/parser.h"

namespace kvp::knowledge {
namespace {

// KVP-DESIGN.md section 3, the seed paper's MOBILE MANIPULATION actions, exactly as printed.
const char* kPaperActions = R"(action moveCloseTo(?l : location)
  preconds:
      !K(isCloseTo = ?l) &
      extern*(isReachableLocation(?l))
  effects:
      add(Kf, isCloseTo = ?l)

action pickUp(?o : object, ?l : location)
  preconds:
      K(handEmpty) &
      K(getObjectLocation(?o) = ?l) &
      K(isCloseTo = ?l) &
      K(knownPosition(?o))
  effects:
      del(Kf, handEmpty),
      add(Kf, inHand(?o)),
      del(Kf, knownPosition(?o))

action putDown(?o : object, ?l : location)
  preconds:
      K(inHand(?o)) &
      K(isCloseTo = ?l) &
      K(knownFreeSpace(?o, ?l)) &
      K(requestedSpaceFor(?l) = ?o)
  effects:
      del(Kf, inHand(?o)),
      add(Kf, handEmpty),
      add(Kf, getObjectLocation(?o) = ?l)
)";

const char* kPaperDeclarations = R"(domain paper
types: object location
predicates: handEmpty inHand(?o : object) knownPosition(?o : object)
            knownFreeSpace(?o : object, ?l : location)
functions: isCloseTo : location
           getObjectLocation(?o : object) : location
           requestedSpaceFor(?l : location) : object
externs: isReachableLocation(?l : location)
)";

std::string paper_domain() { return std::string(kPaperDeclarations) + kPaperActions; }

TEST(Language, PaperActionsParseVerbatim) {
  auto d = parse_domain(paper_domain(), "paper.kvp");
  ASSERT_TRUE(d) << d.error().to_string();
  ASSERT_EQ(d->actions.size(), 3u);
  EXPECT_EQ(d->actions[0].name, "moveCloseTo");
  EXPECT_EQ(d->actions[1].name, "pickUp");
  EXPECT_EQ(d->actions[2].name, "putDown");
  EXPECT_EQ(d->actions[0].pre.kind, ast::Formula::Kind::kAnd);
  EXPECT_EQ(d->actions[0].pre.children[0].kind, ast::Formula::Kind::kNotK);
  EXPECT_EQ(d->actions[0].pre.children[1].kind, ast::Formula::Kind::kExternStar);
  EXPECT_EQ(d->actions[1].effects.size(), 3u);
  EXPECT_EQ(d->actions[2].effects[2].lit.value->name, "?l");
  auto ok = check_domain(*d);
  EXPECT_TRUE(ok) << ok.error().to_string();
}

TEST(Language, DeployDomainHoldsThePaperActionsVerbatim) {
  auto text = read_text_file(std::string(KVP_DOMAINS_DIR) + "/mobile_manipulation.kvp");
  ASSERT_TRUE(text);
  std::string paper(kPaperActions);
  paper.pop_back();  // the final newline is followed by a comment in the file
  EXPECT_NE(text->find(paper), std::string::npos);
}

TEST(Language, PaperActionsGround) {
  auto d = parse_domain(paper_domain(), "paper.kvp");
  ASSERT_TRUE(d);
  auto p = parse_problem(R"(problem one for paper
objects: box : object   here there : location
init: K(handEmpty), K(isCloseTo = here), K(getObjectLocation(box) = here), K(knownPosition(box))
      K(knownFreeSpace(box, there)), K(requestedSpaceFor(there) = box)
goal: K(getObjectLocation(box) = there))",
                         "one.kvp");
  ASSERT_TRUE(p) << p.error().to_string();
  auto c = compile(*d, *p);
  ASSERT_TRUE(c) << c.error().to_string();
  // moveCloseTo(here) is pruned (its precondition !K(isCloseTo = here) can hold, so it stays);
  // putDown(box, here) is pruned: requestedSpaceFor(here) is not box.
  std::vector<std::string> names;
  for (ActionId a = 0; a < static_cast<ActionId>(c->task.actions().size()); ++a)
    names.push_back(c->task.action_name(a));
  EXPECT_NE(std::find(names.begin(), names.end(), "putDown(box, there)"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "putDown(box, here)"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "pickUp(box, here)"), names.end());
}

TEST(Language, ScenarioDomainsAndProblemsCompile) {
  for (const char* pair : {"mobile_manipulation.kvp problems/stacking-05.kvp",
                           "force_sensing.kvp problems/force-03.kvp"}) {
    std::string s(pair);
    std::string dom = std::string(KVP_DOMAINS_DIR) + "/" + s.substr(0, s.find(' '));
    std::string prob = std::string(KVP_DOMAINS_DIR) + "/" + s.substr(s.find(' ') + 1);
    auto c = compile_files(dom, prob);
    ASSERT_TRUE(c) << c.error().to_string();
    EXPECT_GT(c->task.actions().size(), 0u);
  }
}

struct BadInput {
  const char* name;
  const char* domain_tail;  // appended to the paper declarations
  const char* expected;     // "line:column: error: message" prefix after "bad.kvp:"
};

class Diagnostics : public ::testing::TestWithParam<BadInput> {};

TEST_P(Diagnostics, OneClearMessageWithPosition) {
  const BadInput& b = GetParam();
  std::string text = std::string(kPaperDeclarations) + b.domain_tail;
  auto d = parse_domain(text, "bad.kvp");
  std::string msg;
  if (!d) {
    msg = d.error().to_string();
  } else {
    auto ok = check_domain(*d);
    ASSERT_FALSE(ok) << "accepted bad input " << b.name;
    msg = ok.error().to_string();
  }
  EXPECT_EQ(msg.rfind(std::string("bad.kvp:") + b.expected, 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

// The declarations take 8 lines; the tails start on line 9.
INSTANTIATE_TEST_SUITE_P(
    Language, Diagnostics,
    ::testing::Values(
        BadInput{"syntax", "action a(?l : location)\n  preconds: K(handEmpty) &\n  effects:",
                 "11:3: error: expected a query"},
        BadInput{"unknown_predicate", "action a()\n  preconds: K(holding)\n  effects:",
                 "10:15: error: unknown predicate 'holding'"},
        BadInput{"arity", "action a(?o : object)\n  preconds: K(inHand(?o, ?o))\n  effects:",
                 "10:15: error: predicate 'inHand' takes 1 argument, given 2"},
        BadInput{"type", "action a(?l : location)\n  preconds: K(inHand(?l))\n  effects:",
                 "10:22: error: argument 1 of 'inHand' must be of type 'object'"},
        BadInput{"value_type", "action a(?o : object)\n  preconds: K(isCloseTo = ?o)\n  effects:",
                 "10:27: error: 'isCloseTo' has values of type 'location'"},
        BadInput{"undeclared_extern",
                 "action a(?o : object)\n  preconds: extern(isGraspable(?o))\n  effects:",
                 "10:20: error: undeclared extern 'isGraspable'"},
        BadInput{"predicate_as_extern",
                 "action a(?o : object)\n  preconds: extern*(inHand(?o))\n  effects:",
                 "10:21: error: 'inHand' is a predicate, not an extern"},
        BadInput{"unknown_variable", "action a()\n  preconds: K(inHand(?x))\n  effects:",
                 "10:22: error: unknown variable '?x'"},
        BadInput{"unknown_type", "action a(?x : thing)\n  preconds: true\n  effects:",
                 "9:15: error: unknown type 'thing'"},
        BadInput{"bad_db", "action a()\n  preconds: true\n  effects: add(Kq, handEmpty)",
                 "11:16: error: unknown database 'Kq'"},
        BadInput{"bad_char", "action a()\n  preconds: K(handEmpty) $", "10:26: error: unexpected"},
        BadInput{"function_needs_value", "action a()\n  preconds: K(isCloseTo)\n  effects:",
                 "10:15: error: 'isCloseTo' is a function"},
        BadInput{"unterminated", "action a(", "9:10: error: expected a parameter"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Language, ProblemErrors) {
  auto d = parse_domain(paper_domain(), "paper.kvp");
  ASSERT_TRUE(d);
  struct Case {
    const char* text;
    const char* expected;
  } cases[] = {
      {"problem x for other\ngoal: true", "p.kvp:1:15: error: problem is for domain 'other'"},
      {"problem x for paper\nobjects: b : object\ninit: K(inHand(c))\ngoal: true",
       "p.kvp:3:16: error: unknown constant 'c'"},
      {"problem x for paper\nobjects: b : object\ninit: K(inHand(b)) K(!inHand(b))\ngoal: true",
       "p.kvp:3:22: error: 'inHand' is initially known both true and false"},
      {"problem x for paper\nobjects: b : object\ngoal: K(inHand(?o))",
       "p.kvp:3:16: error: unknown variable '?o'"},
      {"problem x for paper\nobjects: b : object\ninit: K(handEmpty)",
       "p.kvp:3:19: error: the problem has no 'goal:' section"},
      {"problem x for paper\nobjects: b : object\ngoal: true\noracle: isVisible(b) = false",
       "p.kvp:4:9: error: undeclared extern 'isVisible'"},
  };
  for (const auto& c : cases) {
    auto p = parse_problem(c.text, "p.kvp");
    std::string msg;
    if (!p) {
      msg = p.error().to_string();
    } else {
      auto r = compile(*d, *p);
      ASSERT_FALSE(r) << c.text;
      msg = r.error().to_string();
    }
    EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << msg;
  }
}

TEST(Language, ExplodingGroundingIsAnError) {
  auto d = parse_domain(R"(domain big
types: t
predicates: p(?a : t)
action a(?a ?b ?c ?d ?e ?f : t)
  preconds: ?a = ?b & ?a != ?b
  effects: add(Kf, p(?a))
)",
                        "big.kvp");
  ASSERT_TRUE(d);
  std::string objs;
  for (int i = 0; i < 20; ++i) objs += " o" + std::to_string(i);
  auto p = parse_problem("problem x for big\nobjects:" + objs + " : t\ngoal: K(p(o1))", "x.kvp");
  ASSERT_TRUE(p);
  auto c = compile(*d, *p);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().to_string().rfind("big.kvp:4:1: error: grounding too large", 0), 0u)
      << c.error().to_string();
}

TEST(Language, MissingFileIsAnError) {
  auto r = compile_files("/nonexistent/d.kvp", "/nonexistent/p.kvp");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().to_string().find("cannot open file"), std::string::npos);
}

}  // namespace
}  // namespace kvp::knowledge
