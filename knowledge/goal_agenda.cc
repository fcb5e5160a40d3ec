#include "knowledge/goal_agenda.h"

#include <algorithm>
#include <functional>
#include <set>

#include "knowledge/task.h"

namespace kvp::knowledge {

std::vector<std::vector<int>> goal_agenda(const RelaxedTask& r, const KnowledgeState& init,
                                          bool latest) {
  const auto& goals = r.goal_facts();
  const int ng = static_cast<int>(goals.size());
  if (ng == 0) return {{}};
  // Relaxed reachability from the initial state: which operators can ever be used.
  const auto& ops = r.ops();
  std::vector<char> fact_ok(r.num_facts(), 0), op_ok(ops.size(), 0);
  std::vector<int> unsat(ops.size());
  std::vector<int> queue;
  r.initial_facts(init, queue);
  for (int f : queue) fact_ok[f] = 1;
  std::vector<char> initially = fact_ok;
  for (size_t o = 0; o < ops.size(); ++o) {
    unsat[o] = static_cast<int>(ops[o].pre.size());
    if (unsat[o] == 0) {
      op_ok[o] = 1;
      for (int g : ops[o].add)
        if (!fact_ok[g]) {
          fact_ok[g] = 1;
          queue.push_back(g);
        }
    }
  }
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    int f = queue[qi];
    for (int o : r.pre_of()[f])
      if (--unsat[o] == 0) {
        op_ok[o] = 1;
        for (int g : ops[o].add)
          if (!fact_ok[g]) {
            fact_ok[g] = 1;
            queue.push_back(g);
          }
      }
  }
  // Backchained landmarks: LM(f) = {f} ∪ ⋃ LM(p) for p in the intersection of the
  // preconditions of f's reachable achievers. Memoized; cycles cut by an in-progress mark.
  std::vector<std::vector<int>> lm(r.num_facts());
  std::vector<char> state(r.num_facts(), 0);  // 0 new, 1 in progress, 2 done
  std::function<const std::vector<int>&(int)> landmarks = [&](int f) -> const std::vector<int>& {
    if (state[f] != 0) return lm[f];
    state[f] = 1;
    std::set<int> out{f};
    if (!initially[f]) {
      std::vector<int> shared;
      bool first = true;
      for (int o : r.achievers()[f]) {
        if (!op_ok[o]) continue;
        if (first) {
          shared = ops[o].pre;
          first = false;
        } else {
          std::vector<int> keep;
          std::set_intersection(shared.begin(), shared.end(), ops[o].pre.begin(), ops[o].pre.end(),
                                std::back_inserter(keep));
          shared.swap(keep);
        }
        if (shared.empty()) break;
      }
      for (int p : shared) {
        if (state[p] == 1) continue;
        const auto& sub = landmarks(p);
        out.insert(sub.begin(), sub.end());
      }
    }
    lm[f].assign(out.begin(), out.end());
    state[f] = 2;
    return lm[f];
  };
  // Facts inconsistent with the goal: other values of a goal term, the complement of a goal
  // literal. An achiever needing one leaves something the goal must change again afterwards.
  std::vector<char> conflict(r.num_facts(), 0);
  const Task& task = r.task();
  for (const Condition& c : task.goal()) {
    if (c.kind == CondKind::kKEq)
      for (auto [v, f] : r.values_of(c.id))
        if (v != c.value) conflict[f] = 1;
    if (c.kind == CondKind::kK) conflict[3 * c.id + 1] = 1;
    if (c.kind == CondKind::kKNot) conflict[3 * c.id] = 1;
  }
  // Goal-consistent landmarks: near a goal (its achievers and theirs), achievers whose
  // preconditions conflict with the goal are set aside when others exist: the final
  // achievement of a goal should not rest on something the goal will have to change (a block
  // placed on one that must still move is not its last placement). Deeper facts use LM.
  std::function<std::set<int>(int, int)> consistent = [&](int f, int depth) {
    std::set<int> out{f};
    if (initially[f]) return out;
    std::vector<int> ach, keep;
    for (int o : r.achievers()[f])
      if (op_ok[o]) ach.push_back(o);
    for (int o : ach) {
      bool ok = true;
      for (int p : ops[o].pre) ok = ok && !conflict[p];
      if (ok) keep.push_back(o);
    }
    if (!keep.empty()) ach.swap(keep);
    std::vector<int> shared;
    for (size_t i = 0; i < ach.size(); ++i) {
      if (i == 0) {
        shared = ops[ach[i]].pre;
      } else {
        std::vector<int> both;
        std::set_intersection(shared.begin(), shared.end(), ops[ach[i]].pre.begin(),
                              ops[ach[i]].pre.end(), std::back_inserter(both));
        shared.swap(both);
      }
      if (shared.empty()) break;
    }
    for (int p : shared) {
      if (p == f) continue;
      if (depth < 2) {
        auto sub = consistent(p, depth + 1);
        out.insert(sub.begin(), sub.end());
      } else if (state[p] != 1) {
        const auto& sub = landmarks(p);
        out.insert(sub.begin(), sub.end());
      }
    }
    return out;
  };
  // before[j] = goals that must precede goal j.
  auto orders = [&](bool goal_consistent) {
    std::vector<std::vector<int>> before(ng);
    for (int j = 0; j < ng; ++j) {
      if (goals[j] < 0) continue;
      std::vector<int> l;
      if (goal_consistent) {
        auto c = consistent(goals[j], 0);
        l.assign(c.begin(), c.end());
      } else {
        l = landmarks(goals[j]);
      }
      for (int i = 0; i < ng; ++i)
        if (i != j && goals[i] >= 0 && goals[i] != goals[j] && !initially[goals[i]] &&
            std::binary_search(l.begin(), l.end(), goals[i]))
          before[j].push_back(i);
    }
    return before;
  };
  auto tiers_of = [&](const std::vector<std::vector<int>>& before) {
    // Longest-path tiers; a cycle (mutual landmarks) merges into one tier via the iteration cap.
    std::vector<int> tier(ng, 0);
    bool changed = true;
    for (int round = 0; changed && round <= ng; ++round) {
      changed = false;
      for (int j = 0; j < ng; ++j)
        for (int i : before[j])
          if (tier[i] + 1 > tier[j] && tier[i] + 1 <= ng) {
            tier[j] = tier[i] + 1;
            changed = true;
          }
    }
    if (changed) std::fill(tier.begin(), tier.end(), 0);
    int last = 0;
    for (int j = 0; j < ng; ++j)
      if (goals[j] >= 0) last = std::max(last, tier[j]);
    // Latest tiers: a goal waits until a goal that must follow it is next; one that nothing
    // must follow waits for the last tier (goals[j] < 0 are there anyway).
    // Except that a goal one of whose achievers also achieves a goal of an earlier tier stays
    // with that goal (not before its own earliest tier; both false now): putting a held
    // container on its target also empties the hand, and a first tier of "hand empty" alone
    // would put it down anywhere and grasp it again (tests/server/core_test.cc,
    // ReplansFromTheExecutedHistory). A goal true now (the empty hand before a stacking task)
    // pulls nothing: every placement achieves it.
    if (!changed && latest) {
      std::vector<int> late(ng, last);
      bool moved = true;
      for (int round = 0; moved && round <= 2 * ng; ++round) {
        moved = false;
        for (int j = 0; j < ng; ++j)
          for (int i : before[j])
            if (late[j] - 1 < late[i]) {
              late[i] = late[j] - 1;
              moved = true;
            }
        if (moved) continue;
        for (int j = 0; j < ng; ++j) {
          if (goals[j] < 0 || initially[goals[j]]) continue;
          for (int o : r.achievers()[goals[j]]) {
            if (!op_ok[o]) continue;
            for (int h = 0; h < ng; ++h) {
              if (h == j || goals[h] < 0 || initially[goals[h]] || late[h] >= late[j]) continue;
              const auto& add = ops[o].add;
              if (std::find(add.begin(), add.end(), goals[h]) == add.end()) continue;
              const int t = std::max(tier[j], late[h]);
              if (t < late[j]) {
                late[j] = t;
                moved = true;
              }
            }
          }
        }
      }
      tier = late;
    }
    for (int j = 0; j < ng; ++j)
      if (goals[j] < 0) tier[j] = last;
    std::vector<std::vector<int>> out(last + 1);
    for (int j = 0; j < ng; ++j) out[tier[j]].push_back(j);
    std::erase_if(out, [](const std::vector<int>& t) { return t.empty(); });
    if (out.empty()) out.push_back({});
    return out;
  };
  auto plain_before = orders(false);
  auto plain = tiers_of(plain_before);
  if (ng < 2) return plain;
  // Landmarks often order only some goals (a reversed stack of even height: only the middle
  // block's place has a single support). Add the goal-consistent orders (a preference, not a
  // necessity; the planner falls back to the whole goal if a tier fails) to the necessary
  // ones; if together they form a cycle, keep whichever alone orders more.
  auto consistent_before = orders(true);
  auto both = plain_before;
  for (int j = 0; j < ng; ++j) {
    for (int i : consistent_before[j])
      if (std::find(both[j].begin(), both[j].end(), i) == both[j].end()) both[j].push_back(i);
    std::sort(both[j].begin(), both[j].end());
  }
  auto merged = tiers_of(both);
  if (merged.size() > 1) return merged;
  auto preferred = tiers_of(consistent_before);
  return preferred.size() > plain.size() ? preferred : plain;
}

}  // namespace kvp::knowledge
