// Sub-plan reuse in tasks with Kx sets: random small tasks (Kx sets, sensing, effects that
// retire sets, negative and Kw queries, conditional effects), each planned with and without
// reuse; every plan must pass the independent validator, and the two must agree on
// solvability.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include <fmt/format.h>
#include "knowledge/extern_oracle.h"
#include "knowledge/planner.h"
#include "knowledge/semantics.h"
#include "knowledge/task.h"
#include "knowledge/validator.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

using testing::compile_text;
using testing::plan_and_validate;

Condition random_atom_query(std::mt19937& rng, AtomId a) {
  switch (rng() % 6) {
    case 0:
      return Condition::k(a);
    case 1:
      return Condition::k_not(a);
    case 2:
      return Condition::not_k(a);
    case 3:
      return Condition::not_k_not(a);
    case 4:
      return Condition::kw(a);
    default:
      return Condition::not_kw(a);
  }
}

Effect random_effect(std::mt19937& rng, AtomId a) {
  switch (rng() % 8) {
    case 0:
      return Effect::add_kf(a);
    case 1:
      return Effect::add_kf_not(a);
    case 2:
      return Effect::del_kf(a);
    case 3:
      return Effect::del_kf_not(a);
    case 4:
      return Effect::del_kw(a);
    default:
      return Effect::add_kw(a);
  }
}

Task random_task(uint32_t seed) {
  std::mt19937 rng(seed);
  TaskBuilder b;
  b.set_name(fmt::format("random-{}", seed));
  const int na = 6 + static_cast<int>(rng() % 4);
  std::vector<AtomId> atoms;
  for (int i = 0; i < na; ++i) atoms.push_back(b.atom(fmt::format("p{}", i), {}));
  auto any_atom = [&] { return atoms[rng() % atoms.size()]; };
  const int nsets = 1 + static_cast<int>(rng() % 3);
  for (int k = 0; k < nsets; ++k) {
    KxSet set;
    const int size = 2 + static_cast<int>(rng() % 2);
    while (static_cast<int>(set.literals.size()) < size) {
      AtomId a = any_atom();
      bool dup = false;
      for (auto [x, pos] : set.literals) dup = dup || x == a;
      if (!dup) set.literals.push_back({a, rng() % 5 != 0});
    }
    b.add_kx(std::move(set));
  }
  for (AtomId a : atoms) {
    if (rng() % 4 == 0) b.init_atom(a, rng() % 2 == 0);
    if (rng() % 3 == 0) b.init_kw(a);
  }
  const int nactions = 8 + static_cast<int>(rng() % 6);
  for (int i = 0; i < nactions; ++i) {
    GroundAction act;
    act.name = fmt::format("a{}", i);
    const int npre = static_cast<int>(rng() % 3);
    for (int j = 0; j < npre; ++j) act.pre.push_back(random_atom_query(rng, any_atom()));
    const int neff = 1 + static_cast<int>(rng() % 2);
    for (int j = 0; j < neff; ++j) act.effects.push_back(random_effect(rng, any_atom()));
    if (rng() % 3 == 0)
      act.conditional.push_back(
          {{random_atom_query(rng, any_atom())}, {random_effect(rng, any_atom())}});
    b.add_action(std::move(act));
  }
  const int ngoal = 1 + static_cast<int>(rng() % 2);
  for (int j = 0; j < ngoal; ++j)
    b.add_goal(rng() % 2 ? Condition::k(any_atom()) : Condition::k_not(any_atom()));
  return std::move(b).build();
}

// Keys in drawers: per key a Kx set over its drawers (sometimes left out, sometimes a set
// across keys added), looking senses one drawer, taking a key moves it out of its drawer
// (retiring its sets), putting it back makes its place known again; random initial knowledge
// and goals (have, or not have after putting back). Many unknowns, so many shared sub-plans.
Task random_keys_task(uint32_t seed) {
  std::mt19937 rng(seed);
  TaskBuilder b;
  b.set_name(fmt::format("keys-{}", seed));
  const int nk = 2 + static_cast<int>(rng() % 2), nd = 2 + static_cast<int>(rng() % 2);
  std::vector<std::vector<AtomId>> in(nk);
  std::vector<AtomId> have;
  for (int k = 0; k < nk; ++k) {
    have.push_back(b.atom(fmt::format("have{}", k), {}));
    for (int d = 0; d < nd; ++d) in[k].push_back(b.atom(fmt::format("in{}_{}", k, d), {}));
  }
  AtomId hand = b.atom("handfree", {});
  b.init_atom(hand, true);
  for (int k = 0; k < nk; ++k) {
    b.init_atom(have[k], false);
    if (rng() % 5 != 0) {
      KxSet set;
      for (AtomId a : in[k]) set.literals.push_back({a, true});
      b.add_kx(std::move(set));
    }
    if (rng() % 4 == 0) b.init_atom(in[k][rng() % nd], false);
  }
  if (rng() % 3 == 0) {
    KxSet set;  // exactly one of two keys in drawer d
    const int d = static_cast<int>(rng() % nd);
    set.literals = {{in[0][d], true}, {in[1][d], true}};
    b.add_kx(std::move(set));
  }
  for (int k = 0; k < nk; ++k)
    for (int d = 0; d < nd; ++d) {
      GroundAction look;
      look.name = fmt::format("look{}_{}", k, d);
      look.pre = {Condition::not_kw(in[k][d])};
      look.effects = {Effect::add_kw(in[k][d])};
      b.add_action(std::move(look));
      GroundAction take;
      take.name = fmt::format("take{}_{}", k, d);
      take.pre = {Condition::k(in[k][d]), Condition::k(hand)};
      take.effects = {Effect::add_kf(have[k]), Effect::del_kf(in[k][d]), Effect::add_kf_not(hand)};
      b.add_action(std::move(take));
      GroundAction put;
      put.name = fmt::format("put{}_{}", k, d);
      put.pre = {Condition::k(have[k])};
      put.effects = {Effect::add_kf_not(have[k]), Effect::add_kf(in[k][d]), Effect::add_kf(hand)};
      if (rng() % 2)
        put.conditional.push_back(
            {{Condition::not_k(in[k][(d + 1) % nd])}, {Effect::add_kf_not(in[k][(d + 1) % nd])}});
      b.add_action(std::move(put));
    }
  for (int k = 0; k < nk; ++k) {
    switch (rng() % 3) {
      case 0:
        b.add_goal(Condition::k(in[k][rng() % nd]));
        break;
      case 1:
        b.add_goal(Condition::k_not(in[k][rng() % nd]));
        break;
      default:
        break;
    }
  }
  if (rng() % 2) b.add_goal(Condition::k(hand));
  return std::move(b).build();
}

TEST(KxReuse, RandomTasksValidateAndAgreeWithoutReuse) {
  int solved = 0, reused_plans = 0;
  long reused = 0;
  for (uint32_t seed = 1; seed <= 240; ++seed) {
    Task task = seed % 4 == 0 ? random_task(seed) : random_keys_task(seed);
    PlannerOptions on, off;
    on.time_limit_s = off.time_limit_s = 1;
    on.node_limit = off.node_limit = 5'000;
    off.reuse_with_kx = false;
    SymbolicOracle o1(SymbolicRules{}), o2(SymbolicRules{});
    PlanResult r0 = plan(task, o2, off);
    PlanResult r = plan(task, o1, on);
    if (r.status == PlanStatus::kSolved) {
      SymbolicOracle check(SymbolicRules{});
      ValidationResult v = validate(task, r.plan, check);
      EXPECT_TRUE(v.ok) << "seed " << seed << ": " << v.message << "\n" << to_text(task, r.plan);
      ++solved;
      reused += r.stats.reused;
      if (r.stats.reused > 0) ++reused_plans;
    }
    if (r.status != PlanStatus::kLimitReached && r0.status != PlanStatus::kLimitReached) {
      EXPECT_EQ(r.status, r0.status) << "seed " << seed;
    }
  }
  // The batch must exercise reuse at all, or it tests nothing.
  EXPECT_GT(solved, 40);
  EXPECT_GE(reused_plans, 10) << reused << " reuses in " << solved << " solved tasks";
}

TEST(KxReuse, IndependentUnknownsShareTheirContinuations) {
  // Two keys, each in one of two drawers (Kx). What is done for key k2 does not depend on where
  // key k1 was: with reuse, k2's sub-plan is stored once, not once per k1 outcome.
  auto c = compile_text(R"(domain keys
types: key drawer
predicates: in(?k : key, ?d : drawer) have(?k : key)
action look(?k : key, ?d : drawer)
  preconds: !Kw(in(?k, ?d))
  effects: add(Kw, in(?k, ?d))
action take(?k : key, ?d : drawer)
  preconds: K(in(?k, ?d))
  effects: add(Kf, have(?k)), del(Kf, in(?k, ?d))
)",
                        R"(problem p for keys
objects: k1 k2 k3 : key
         a b : drawer
init: Kx(in(k1, a) | in(k1, b)), Kx(in(k2, a) | in(k2, b)), Kx(in(k3, a) | in(k3, b))
goal: K(have(k1)) & K(have(k2)) & K(have(k3)))");
  PlannerOptions off;
  off.reuse_with_kx = false;
  PlanResult r0 = plan_and_validate(c, off);
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r0.status, PlanStatus::kSolved);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r0.stats.reused, 0);
  EXPECT_GT(r.stats.reused, 0);
  // Same unfolded tree (8 outcome combinations), fewer stored nodes.
  EXPECT_EQ(r.plan.tree_size().leaves, r0.plan.tree_size().leaves);
  EXPECT_LT(r.plan.tree_size().stored_branches, r0.plan.tree_size().stored_branches);
}

}  // namespace
}  // namespace kvp::knowledge
