// FFHeuristic::evaluate pops its open facts from a bucket queue (knowledge/relaxation.h). The
// pop order decides the best supporters among equal costs, so it must be exactly the order of
// the (cost, key) pair heap it replaced: otherwise the search, and every plan, changes. These
// tests keep a copy of that pair-heap evaluation and compare h and the helpful actions on the
// states of real searches (wumpus05: cost-0 inference axioms; colorballs: many ties) and on a
// task whose costs pass the bucket range (the overflow heap).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/relaxation.h"
#include "knowledge/semantics.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;

// The evaluation before the bucket queue, written plainly: h_add by Dijkstra over a
// std::priority_queue of (cost, fact id), then the FF relaxed plan from best supporters.
struct Reference {
  int h = kn::FFHeuristic::kInfinity;
  std::vector<kn::ActionId> helpful;
};

Reference reference_ff(const kn::RelaxedTask& r, const kn::KnowledgeState& s,
                       const std::vector<int>& goal) {
  const int inf = kn::FFHeuristic::kInfinity;
  const auto& ops = r.ops();
  std::vector<int> cost(r.num_facts(), inf), sup(r.num_facts(), -1), done(r.num_facts(), 0);
  std::vector<int> unsat(ops.size()), op_cost(ops.size(), 0);
  for (size_t o = 0; o < ops.size(); ++o) unsat[o] = static_cast<int>(ops[o].pre.size());
  std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>, std::greater<>> q;
  std::vector<int> init;
  r.initial_facts(s, init);
  for (int f : init)
    if (cost[f] != 0) {
      cost[f] = 0;
      q.emplace(0, f);
    }
  auto fire = [&](size_t o) {
    const int c = op_cost[o] + ops[o].cost;
    for (int g : ops[o].add)
      if (c < cost[g]) {
        cost[g] = c;
        sup[g] = static_cast<int>(o);
        q.emplace(c, g);
      }
  };
  for (size_t o = 0; o < ops.size(); ++o)
    if (ops[o].pre.empty()) fire(o);
  size_t left = 0;
  std::vector<char> is_goal(r.num_facts(), 0);
  for (int g : goal)
    if (g >= 0 && !is_goal[g]) is_goal[g] = 1, ++left;
  while (!q.empty() && left > 0) {
    auto [c, f] = q.top();
    q.pop();
    if (c > cost[f] || done[f]) continue;
    done[f] = 1;
    if (is_goal[f]) --left;
    for (int o : r.pre_of()[f]) {
      op_cost[o] = std::min(op_cost[o] + c, inf / 4);
      if (--unsat[o] == 0) fire(o);
    }
  }
  Reference out;
  for (int g : goal)
    if (g == kn::RelaxedTask::kImpossible || (g >= 0 && cost[g] == inf)) return out;
  std::vector<char> seen(r.num_facts(), 0), used(ops.size(), 0), counted(r.task().actions().size());
  std::vector<int> open;
  for (int g : goal)
    if (g >= 0) open.push_back(g);
  out.h = 0;
  while (!open.empty()) {
    const int f = open.back();
    open.pop_back();
    if (seen[f]) continue;
    seen[f] = 1;
    const int o = sup[f];
    if (o < 0 || used[o]) continue;
    used[o] = 1;
    const auto& op = ops[o];
    if (op.action >= 0 && !counted[op.action]) counted[op.action] = 1, out.h += op.cost;
    if (op.action < 0 && op.branch >= 0) out.h += op.cost;
    bool now = true;
    for (int p : op.pre) {
      open.push_back(p);
      if (cost[p] != 0) now = false;
    }
    if (now && op.action >= 0) out.helpful.push_back(op.action);
  }
  std::sort(out.helpful.begin(), out.helpful.end());
  out.helpful.erase(std::unique(out.helpful.begin(), out.helpful.end()), out.helpful.end());
  return out;
}

// Compares the two on `steps` states of a random walk from the initial state (applicable
// actions and branch outcomes chosen at random, seeded).
void compare_on_walk(const kn::Task& task, int steps, unsigned seed) {
  const kn::RelaxedTask relaxed(task);
  kn::FFHeuristic ff(relaxed);
  std::mt19937 rng(seed);
  kn::KnowledgeState s = task.initial_state();
  for (int i = 0; i < steps; ++i) {
    kn::FFHeuristic::Helpful helpful;
    const int h = ff.evaluate(s, relaxed.goal_facts(), &helpful);
    const Reference ref = reference_ff(relaxed, s, relaxed.goal_facts());
    ASSERT_EQ(h, ref.h) << "state " << i;
    if (h != kn::FFHeuristic::kInfinity) {
      ASSERT_EQ(helpful.actions, ref.helpful) << "state " << i;
    }
    std::vector<kn::ActionId> app;
    for (kn::ActionId a = 0; a < static_cast<kn::ActionId>(task.actions().size()); ++a)
      if (kn::applicable(task, a, s, nullptr)) app.push_back(a);
    if (app.empty()) break;
    s = kn::apply(task, app[rng() % app.size()], s, nullptr);
  }
}

kn::Task translate_shared(const std::string& instance) {
  const std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg/" + instance + "/";
  auto input = load_pddl(dir + "d.pddl", dir + "p.pddl");
  if (!input) throw std::runtime_error(input.error().to_string());
  auto g = ground(*input);
  if (!g) throw std::runtime_error(g.error().to_string());
  auto t = to_knowledge_task(*g, TranslateOptions{});
  if (!t) throw std::runtime_error(t.error().to_string());
  return std::move(t->task);
}

TEST(FFQueue, SameValuesAndHelpfulActionsAsThePairHeapOnSuiteStates) {
  for (const char* instance : {"wumpus/wumpus05", "colorballs/colorballs-04-2", "doors/doors5"}) {
    const std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg/" + instance;
    if (!std::filesystem::exists(dir + "/p.pddl")) continue;
    SCOPED_TRACE(instance);
    const kn::Task task = translate_shared(instance);
    for (unsigned seed : {1u, 2u, 3u}) compare_on_walk(task, 40, seed);
  }
}

// A chain of costly actions: h_add costs 700, 1400, 2100 pass the 1024 buckets, and the
// cheaper chain must win over the direct action of cost 2500.
TEST(FFQueue, CostsBeyondTheBucketsAreOrderedToo) {
  kn::TaskBuilder b;
  std::vector<kn::AtomId> p;
  for (int i = 0; i < 4; ++i) p.push_back(b.atom("p" + std::to_string(i), {}));
  for (int i = 0; i < 3; ++i) {
    kn::GroundAction a;
    a.name = "step" + std::to_string(i);
    a.pre = {kn::Condition::k(p[i])};
    a.effects = {kn::Effect::add_kf(p[i + 1])};
    a.cost = 700;
    b.add_action(std::move(a));
  }
  kn::GroundAction direct;
  direct.name = "direct";
  direct.pre = {kn::Condition::k(p[0])};
  direct.effects = {kn::Effect::add_kf(p[3])};
  direct.cost = 2500;
  b.add_action(std::move(direct));
  b.init_atom(p[0], true);
  b.add_goal(kn::Condition::k(p[3]));
  const kn::Task task = std::move(b).build();
  const kn::RelaxedTask relaxed(task);
  kn::FFHeuristic ff(relaxed);
  kn::FFHeuristic::Helpful helpful;
  EXPECT_EQ(ff.evaluate(task.initial_state(), relaxed.goal_facts(), &helpful), 2100);
  EXPECT_EQ(helpful.actions, std::vector<kn::ActionId>{0});
  EXPECT_EQ(reference_ff(relaxed, task.initial_state(), relaxed.goal_facts()).h, 2100);
  // And again: the first evaluation stopped early, leaving keys that must not leak.
  EXPECT_EQ(ff.evaluate(task.initial_state(), relaxed.goal_facts(), nullptr), 2100);
}

}  // namespace
}  // namespace kvp::pddl
