// Compiler: optimistic relaxed reachability, dropping ground actions that can never apply.
#include "knowledge/compile_internal.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace kvp::knowledge::compile_internal {

// Optimistic reachability (negative queries, externs and forallK ignored; Kw gives both
// truth values). Actions never applicable under it are dropped.
void Compiler::prune_unreachable(std::vector<GroundAction>& actions) {
  const Task& t = b_.peek();
  size_t na = t.atoms().size(), nt = t.terms().size();
  std::vector<char> at, af, aw, kv, anyv;
  std::set<std::pair<TermId, ObjectId>> vals;
  std::vector<char> reached;
  const auto& init = t.initial();
  auto ok = [&](const Condition& c) {
    switch (c.kind) {
      case CondKind::kK:
        return at[c.id] != 0;
      case CondKind::kKNot:
        return af[c.id] != 0;
      case CondKind::kKw:
        return at[c.id] || af[c.id] || aw[c.id];
      case CondKind::kKEq: {
        const auto& rt = t.objects()[c.value].runtime_of;
        if (rt && *rt == c.id) return kv[c.id] || anyv[c.id];
        return vals.count({c.id, c.value}) != 0;
      }
      case CondKind::kKv:
        return kv[c.id] || anyv[c.id];
      case CondKind::kFalse:
        return false;
      default:
        return true;
    }
  };
  auto all_ok = [&](const std::vector<Condition>& cs) {
    for (const auto& c : cs)
      if (!ok(c)) return false;
    return true;
  };
  auto fire = [&](const Effect& e) {
    bool changed = false;
    auto set = [&](char& x) {
      if (!x) {
        x = 1;
        changed = true;
      }
    };
    switch (e.kind) {
      case EffectKind::kAddKf:
        set(at[e.id]);
        break;
      case EffectKind::kAddKfNot:
        set(af[e.id]);
        break;
      case EffectKind::kAddKw:
        set(aw[e.id]);
        set(at[e.id]);
        set(af[e.id]);
        break;
      case EffectKind::kSetValue:
        if (vals.insert({e.id, e.value}).second) changed = true;
        set(anyv[e.id]);
        break;
      case EffectKind::kAddKv:
        set(kv[e.id]);
        break;
      default:
        break;
    }
    return changed;
  };
  // The fixpoint from the initial knowledge plus, optionally, one more known query.
  auto run = [&](const Condition* extra) {
    at.assign(na, 0);
    af.assign(na, 0);
    aw.assign(na, 0);
    kv.assign(nt, 0);
    anyv.assign(nt, 0);
    vals.clear();
    if (extra != nullptr) {
      if (extra->kind == CondKind::kK) at[extra->id] = 1;
      if (extra->kind == CondKind::kKNot) af[extra->id] = 1;
      if (extra->kind == CondKind::kKEq) {
        vals.insert({extra->id, extra->value});
        anyv[extra->id] = 1;
      }
    }
    for (auto [a, v] : init.kf_atoms) (v ? at : af)[a] = 1;
    for (auto [term, v] : init.kf_values) {
      vals.insert({term, v});
      anyv[term] = 1;
    }
    for (AtomId a : init.kw) at[a] = af[a] = 1;
    for (TermId term : init.kv) kv[term] = 1;
    for (const auto& s : t.kx_sets())
      for (auto [a, pos] : s.literals) {
        (void)pos;
        at[a] = af[a] = 1;
      }
    reached.assign(actions.size(), 0);
    bool changed = true;
    while (changed) {
      changed = false;
      for (size_t i = 0; i < actions.size(); ++i) {
        const auto& a = actions[i];
        if (!reached[i]) {
          if (!all_ok(a.pre)) continue;
          reached[i] = 1;
          changed = true;
          for (const auto& e : a.effects) changed |= fire(e);
        }
        for (const auto& ce : a.conditional)
          if (all_ok(ce.condition))
            for (const auto& e : ce.effects) changed |= fire(e);
      }
    }
    return all_ok(t.goal());
  };
  if (!run(nullptr)) {
    // Some goal is unreachable even optimistically: which single query, known initially,
    // would make every goal reachable? (Candidates: unreachable preconditions of the actions
    // that never apply; at most 64 tried.) The last run restores the real fixpoint.
    // Candidates: unreachable preconditions of the actions that never apply, most needed
    // first (a forgotten K(handEmpty) blocks every pickUp and perceive; K(inHand(b1)) would
    // also unlock the relaxation, through fewer actions). The ones needed by the most actions
    // among those that work are reported; at most 64 are tried.
    std::map<std::tuple<int, int32_t, ObjectId>, std::pair<int, Condition>> count;
    for (size_t i = 0; i < actions.size(); ++i) {
      if (reached[i]) continue;
      for (const Condition& c : actions[i].pre) {
        if (ok(c) ||
            !(c.kind == CondKind::kK || c.kind == CondKind::kKNot || c.kind == CondKind::kKEq))
          continue;
        if (c.kind == CondKind::kKEq && t.objects()[c.value].runtime_of) continue;
        auto& slot = count[{static_cast<int>(c.kind), c.id, c.value}];
        slot.first += 1;
        slot.second = c;
      }
    }
    std::vector<std::pair<int, Condition>> ranked;
    for (const auto& [key, v] : count) ranked.push_back(v);
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    if (ranked.size() > 64) ranked.resize(64);
    int best = -1;
    for (const auto& [n, c] : ranked) {
      if (n < best) break;
      if (run(&c)) {
        best = n;
        b_.add_missing_knowledge(t.condition_name(c));
      }
    }
    run(nullptr);
  }
  std::vector<GroundAction> kept;
  for (size_t i = 0; i < actions.size(); ++i) {
    if (!reached[i]) continue;
    auto& a = actions[i];
    std::erase_if(a.foralls, [&](const Implication& imp) { return !all_ok(imp.antecedent); });
    std::erase_if(a.conditional,
                  [&](const ConditionalEffect& ce) { return !all_ok(ce.condition); });
    kept.push_back(std::move(a));
  }
  actions = std::move(kept);
}

}  // namespace kvp::knowledge::compile_internal
