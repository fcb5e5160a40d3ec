// Failure explanations from relaxed reachability (explain.h).
#include "knowledge/explain.h"

#include <fmt/format.h>

#include <functional>
#include <set>

#include "knowledge/semantics.h"

namespace kvp::knowledge {
namespace {

// Relaxed reachability from `init` using the operators `allowed` admits.
std::vector<char> reach(const RelaxedTask& r, const std::vector<int>& init,
                        const std::function<bool(int)>& allowed) {
  const auto& ops = r.ops();
  std::vector<char> reached(r.num_facts(), 0);
  std::vector<int> unsat(ops.size());
  std::vector<int> queue;
  for (size_t o = 0; o < ops.size(); ++o) unsat[o] = static_cast<int>(ops[o].pre.size());
  auto fire = [&](int o) {
    if (!allowed(o)) return;
    for (int f : ops[o].add)
      if (!reached[f]) {
        reached[f] = 1;
        queue.push_back(f);
      }
  };
  for (int f : init)
    if (!reached[f]) {
      reached[f] = 1;
      queue.push_back(f);
    }
  for (size_t o = 0; o < ops.size(); ++o)
    if (unsat[o] == 0) fire(static_cast<int>(o));
  while (!queue.empty()) {
    int f = queue.back();
    queue.pop_back();
    for (int o : r.pre_of()[f])
      if (--unsat[o] == 0) fire(o);
  }
  return reached;
}

struct GoalFact {
  int fact;
  std::string name;
};

std::vector<GoalFact> goal_facts(const RelaxedTask& r) {
  const Task& task = r.task();
  std::vector<GoalFact> out;
  for (size_t g = 0; g < task.goal().size(); ++g)
    out.push_back({r.goal_facts()[g], task.condition_name(task.goal()[g])});
  for (size_t g = 0; g < task.goal_foralls().size(); ++g)
    out.push_back({r.goal_forall_facts()[g], fmt::format("forallK goal {}", g + 1)});
  return out;
}

std::vector<std::string> unreached(const std::vector<GoalFact>& goals,
                                   const std::vector<char>& reached,
                                   std::vector<int>* facts = nullptr) {
  std::vector<std::string> out;
  for (const auto& g : goals) {
    if (g.fact == RelaxedTask::kIgnored) continue;
    if (g.fact == RelaxedTask::kImpossible || !reached[g.fact]) {
      out.push_back(g.name);
      if (facts != nullptr && g.fact >= 0) facts->push_back(g.fact);
    }
  }
  return out;
}

// Operators that could contribute to the unreached `facts`: achievers, and recursively the
// achievers of their unreached preconditions.
std::vector<int> relevant_ops(const RelaxedTask& r, const std::vector<int>& facts,
                              const std::vector<char>& reached, std::vector<int>* missing_facts) {
  std::vector<char> seen(r.num_facts(), 0), op_seen(r.ops().size(), 0);
  std::vector<int> todo = facts, out;
  for (int f : facts) seen[f] = 1;
  while (!todo.empty()) {
    int f = todo.back();
    todo.pop_back();
    if (missing_facts != nullptr) missing_facts->push_back(f);
    for (int o : r.achievers()[f]) {
      if (op_seen[o]) continue;
      op_seen[o] = 1;
      out.push_back(o);
      for (int p : r.ops()[o].pre)
        if (!reached[p] && !seen[p]) {
          seen[p] = 1;
          todo.push_back(p);
        }
    }
  }
  return out;
}

}  // namespace

std::string FailureExplanation::to_string() const {
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    const size_t shown = std::min<size_t>(v.size(), 8);
    for (size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + v[i];
    if (v.size() > shown) s += fmt::format(" and {} more", v.size() - shown);
    return s;
  };
  std::string out;
  if (!unreachable_goals.empty()) {
    out = "no relaxed plan reaches " + list(unreachable_goals);
    if (!missing.empty())
      out += "; each becomes reachable with " + list(missing) + " in the initial knowledge";
  }
  if (!blocked_goals.empty()) {
    if (!out.empty()) out += "; ";
    out +=
        "without the extern checks that never held, no relaxed plan reaches " + list(blocked_goals);
    if (!failed_externs.empty()) out += "; failed checks: " + list(failed_externs);
  }
  if (out.empty())
    out =
        "every goal condition is reachable when deletions and negative preconditions are "
        "ignored: the actions interfere";
  return out;
}

FailureExplanation explain_failure(const RelaxedTask& r, const KnowledgeState& start,
                                   ExternCache& cache) {
  FailureExplanation e;
  const Task& task = r.task();
  const auto goals = goal_facts(r);
  std::vector<int> init;
  r.initial_facts(start, init);
  auto all = [](int) { return true; };
  const std::vector<char> optimistic = reach(r, init, all);
  std::vector<int> lost;
  e.unreachable_goals = unreached(goals, optimistic, &lost);
  if (!e.unreachable_goals.empty()) {
    // Candidate missing facts: the unreached facts the unreached goals backchain to.
    std::vector<int> candidates;
    relevant_ops(r, lost, optimistic, &candidates);
    int tried = 0;
    for (int f : candidates) {
      if (f >= 3 * task.num_atoms() || f % 3 == 2) continue;  // name atoms' K / K(!) only
      if (++tried > kMaxCandidates) break;
      std::vector<int> more = init;
      more.push_back(f);
      if (unreached(goals, reach(r, more, all)).empty())
        e.missing.push_back(f % 3 == 0 ? fmt::format("K({})", task.atom_name(f / 3))
                                       : fmt::format("K(!{})", task.atom_name(f / 3)));
    }
    // The front end may have dropped the actions that would need it (grounding prunes
    // actions that can never apply) and found it there.
    if (e.missing.empty()) e.missing = task.missing_knowledge();
    return e;
  }
  // Every goal is reachable optimistically: do the externs block it? A check counts as failing
  // when it fails in the start state and held in no state the search evaluated it in (checks
  // that depend on the state, e.g. free space, fail somewhere and hold elsewhere).
  std::vector<char> op_ok(r.ops().size(), 1);
  std::vector<std::vector<ExternAtomId>> op_failed(r.ops().size());
  for (size_t o = 0; o < r.ops().size(); ++o) {
    ActionId a = r.ops()[o].action;
    if (a < 0) continue;
    for (const Condition& c : task.actions()[a].pre)
      if (c.is_extern() && !cache.holds(c.id, start) && !cache.ever_held(c.id)) {
        op_ok[o] = 0;
        op_failed[o].push_back(c.id);
      }
  }
  const std::vector<char> actual = reach(r, init, [&](int o) { return op_ok[o] != 0; });
  std::vector<int> blocked;
  e.blocked_goals = unreached(goals, actual, &blocked);
  if (e.blocked_goals.empty()) return e;
  std::set<ExternAtomId> named;
  for (int o : relevant_ops(r, blocked, actual, nullptr)) {
    bool pre_ok = true;
    // The frontier: operators the real checks leave reachable but for a failing extern (a check
    // further on, e.g. free space at a goal never approached, is not named).
    for (int p : r.ops()[o].pre) pre_ok = pre_ok && actual[p];
    if (!pre_ok) continue;
    for (ExternAtomId x : op_failed[o])
      if (named.insert(x).second) {
        const std::string& why = cache.evaluate(x, start).payload;
        e.failed_externs.push_back(why.empty() || why == task.extern_name(x)
                                       ? task.extern_name(x)
                                       : fmt::format("{}: {}", task.extern_name(x), why));
      }
  }
  return e;
}

}  // namespace kvp::knowledge
