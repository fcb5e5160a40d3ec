// Knowledge states and PKS updates: Kf without closed world, Kw/Kv retirement, Kx inference,
// hashing and equality, the extern cache.
#include <gtest/gtest.h>

#include <random>
#include <unordered_set>

#include "knowledge/extern_oracle.h"
#include "knowledge/semantics.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

struct Fixture {
  Task task;
  AtomId p, q, r;
  TermId loc;
  ObjectId l1, l2;
  ActionId set_p, del_p, sense_q, move;
};

GroundAction named(std::string name, std::vector<ObjectId> args = {}) {
  GroundAction a;
  a.name = std::move(name);
  a.args = std::move(args);
  return a;
}

Fixture make() {
  TaskBuilder b;
  TypeId t = b.add_type("location");
  Fixture f;
  f.l1 = b.add_object("l1", t);
  f.l2 = b.add_object("l2", t);
  f.p = b.atom("p", {});
  f.q = b.atom("q", {});
  f.r = b.atom("r", {});
  f.loc = b.term("at", {}, t);
  GroundAction a = named("setP");
  a.effects = {Effect::add_kf(f.p)};
  f.set_p = b.add_action(a);
  GroundAction d = named("delP");
  d.effects = {Effect::del_kf(f.p)};
  f.del_p = b.add_action(d);
  GroundAction s = named("senseQ");
  s.effects = {Effect::add_kw(f.q)};
  f.sense_q = b.add_action(s);
  GroundAction m = named("move", {f.l2});
  m.pre = {Condition::not_k_eq(f.loc, f.l2)};
  m.effects = {Effect::set_value(f.loc, f.l2)};
  m.conditional = {ConditionalEffect{{Condition::k(f.p)}, {Effect::add_kf_not(f.r)}}};
  f.move = b.add_action(m);
  b.init_value(f.loc, f.l1);
  b.add_kx(KxSet{{{f.q, true}, {f.r, true}}});
  b.add_goal(Condition::k_eq(f.loc, f.l2));
  f.task = std::move(b).build();
  return f;
}

TEST(Semantics, NoClosedWorldAndDeletionLosesKnowledge) {
  Fixture f = make();
  KnowledgeState s = f.task.initial_state();
  EXPECT_FALSE(holds(f.task, Condition::k(f.p), s, nullptr));
  EXPECT_FALSE(holds(f.task, Condition::k_not(f.p), s, nullptr));
  EXPECT_TRUE(holds(f.task, Condition::not_k(f.p), s, nullptr));
  s = apply(f.task, f.set_p, s, nullptr);
  EXPECT_TRUE(holds(f.task, Condition::k(f.p), s, nullptr));
  EXPECT_TRUE(holds(f.task, Condition::kw(f.p), s, nullptr));
  s = apply(f.task, f.del_p, s, nullptr);
  EXPECT_EQ(s.kf(f.p), Truth::kUnknown);  // del(Kf, p): p unknown, not false
  EXPECT_FALSE(holds(f.task, Condition::k_not(f.p), s, nullptr));
}

TEST(Semantics, FunctionValuesAndConditionalEffects) {
  Fixture f = make();
  KnowledgeState s0 = f.task.initial_state();
  EXPECT_TRUE(holds(f.task, Condition::k_eq(f.loc, f.l1), s0, nullptr));
  EXPECT_TRUE(holds(f.task, Condition::kv(f.loc), s0, nullptr));
  ASSERT_TRUE(applicable(f.task, f.move, s0, nullptr));
  KnowledgeState s1 = apply(f.task, f.move, s0, nullptr);
  EXPECT_TRUE(holds(f.task, Condition::k_eq(f.loc, f.l2), s1, nullptr));
  EXPECT_FALSE(holds(f.task, Condition::k_eq(f.loc, f.l1), s1, nullptr));
  EXPECT_EQ(s1.kf(f.r), Truth::kUnknown);  // condition K(p) false before the action
  KnowledgeState s2 = apply(f.task, f.move, apply(f.task, f.set_p, s0, nullptr), nullptr);
  EXPECT_EQ(s2.kf(f.r), Truth::kFalse);
  EXPECT_FALSE(applicable(f.task, f.move, s1, nullptr));
  EXPECT_NE(why_not_applicable(f.task, f.move, s1, nullptr)->find("!K(at = l2)"),
            std::string::npos);
}

TEST(Semantics, KxInferenceAndBranching) {
  Fixture f = make();
  KnowledgeState s = apply(f.task, f.sense_q, f.task.initial_state(), nullptr);
  EXPECT_TRUE(holds(f.task, Condition::kw(f.q), s, nullptr));
  ASSERT_TRUE(can_branch(s, f.q));
  auto yes = branch(f.task, s, f.q, true);
  auto no = branch(f.task, s, f.q, false);
  ASSERT_TRUE(yes && no);
  EXPECT_EQ(yes->kf(f.r), Truth::kFalse);  // one true: the others false
  EXPECT_EQ(no->kf(f.r), Truth::kTrue);    // all but one false: the last true
  EXPECT_FALSE(can_branch(*yes, f.q));
}

TEST(Semantics, WorldChangeRetiresKwAndKx) {
  Fixture f = make();
  KnowledgeState s = apply(f.task, f.sense_q, f.task.initial_state(), nullptr);
  // move with K(p) sets r false: a world change on r retires the Kx set, so q stays unknown.
  s = apply(f.task, f.set_p, s, nullptr);
  s = apply(f.task, f.move, s, nullptr);
  EXPECT_EQ(s.kf(f.r), Truth::kFalse);
  EXPECT_EQ(s.kf(f.q), Truth::kUnknown);
  EXPECT_FALSE(s.kx_active(0));
}

TEST(Semantics, HashingAndEquality) {
  Fixture f = make();
  KnowledgeState a = f.task.initial_state();
  KnowledgeState b = apply(f.task, f.del_p, apply(f.task, f.set_p, a, nullptr), nullptr);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.hash(), b.hash());
  KnowledgeState c = apply(f.task, f.set_p, a, nullptr);
  EXPECT_FALSE(a == c);
  std::unordered_set<KnowledgeState, StateHash> set{a, b, c};
  EXPECT_EQ(set.size(), 2u);
  EXPECT_LT(a.memory_bytes(), 200u);
}

class CountingOracle : public ExternOracle {
 public:
  explicit CountingOracle(AtomId watched) : watched_(watched) {}
  std::optional<StateFootprint> footprint(const Task&, ExternAtomId) const override {
    return StateFootprint{{watched_}, {}};
  }
  ExternResult evaluate(const Task&, ExternAtomId, const KnowledgeState& s) override {
    ++calls;
    return {s.kf(watched_) == Truth::kTrue, "motion"};
  }
  int calls = 0;

 private:
  AtomId watched_;
};

// known_true_word packs "known true" 64 atoms at a time (the planner's reuse filter reads it):
// for every atom count around word edges and random knowledge, bit i of word k is kf(64k + i).
TEST(Semantics, KnownTrueWordsMatchKfForEveryAtom) {
  std::mt19937_64 rng(7);
  for (int na : {1, 5, 63, 64, 65, 127, 128, 129, 300}) {
    for (int nt : {0, 3}) {
      KnowledgeState s(na, nt, 2);
      for (AtomId a = 0; a < na; ++a) {
        s.set_kf(a, static_cast<Truth>(rng() % 3));
        s.set_kw(a, rng() % 2 == 0);
      }
      for (int w = 0; 64 * w < na; ++w) {
        const uint64_t word = s.known_true_word(w);
        for (int i = 0; i < 64; ++i) {
          const AtomId a = 64 * w + i;
          const bool expect = a < na && s.kf(a) == Truth::kTrue;
          ASSERT_EQ(((word >> i) & 1u) != 0, expect) << "atoms " << na << " atom " << a;
        }
      }
    }
  }
}

TEST(ExternCache, KeyedByAtomAndFootprint) {
  Fixture f = make();
  CountingOracle oracle(f.p);
  ExternCache cache(f.task, oracle);
  KnowledgeState s = f.task.initial_state();
  KnowledgeState moved = apply(f.task, f.move, s, nullptr);  // changes `at`, not p
  EXPECT_FALSE(cache.holds(0, s));
  EXPECT_FALSE(cache.holds(0, moved));  // same footprint values: cached
  EXPECT_EQ(oracle.calls, 1);
  KnowledgeState with_p = apply(f.task, f.set_p, s, nullptr);
  EXPECT_TRUE(cache.holds(0, with_p));
  EXPECT_EQ(cache.evaluate(0, with_p).payload, "motion");
  EXPECT_EQ(oracle.calls, 2);
  EXPECT_EQ(cache.hits(), 2);
}

TEST(ExternCache, SymbolicOracleRules) {
  auto c = testing::compile_text(R"(domain d
types: o
predicates: held(?x : o) seen(?x : o)
externs: visible(?x : o)
action look(?x : o)
  preconds: extern(visible(?x))
  effects: add(Kf, seen(?x))
action hold(?x : o)
  preconds: true
  effects: add(Kf, held(?x))
)",
                                 R"(problem p for d
objects: a b : o
goal: K(seen(a)) & K(seen(b))
oracle:
  visible(a) = false when K(held(b)) payload "b occludes a"
  visible(?x) = true)");
  SymbolicOracle oracle(c.oracle);
  ExternCache cache(c.task, oracle);
  KnowledgeState s = c.task.initial_state();
  ExternAtomId va = -1;
  for (ExternAtomId e = 0; e < static_cast<ExternAtomId>(c.task.extern_atoms().size()); ++e)
    if (c.task.extern_name(e) == "visible(a)") va = e;
  ASSERT_GE(va, 0);
  EXPECT_TRUE(cache.holds(va, s));
  ActionId hold_b = -1;
  for (ActionId a = 0; a < static_cast<ActionId>(c.task.actions().size()); ++a)
    if (c.task.action_name(a) == "hold(b)") hold_b = a;
  ASSERT_GE(hold_b, 0);
  KnowledgeState s2 = apply(c.task, hold_b, s, nullptr);
  EXPECT_FALSE(cache.holds(va, s2));
  EXPECT_EQ(cache.evaluate(va, s2).payload, "b occludes a");
}

}  // namespace
}  // namespace kvp::knowledge
