// Compiler: optimistic relaxed reachability, dropping ground actions that can never apply.
#include "knowledge/compile_internal.h"

#include <set>

namespace kvp::knowledge::compile_internal {

// Optimistic reachability (negative queries, externs and forallK ignored; Kw gives both
// truth values). Actions never applicable under it are dropped.
void Compiler::prune_unreachable(std::vector<GroundAction>& actions) {
  const Task& t = b_.peek();
  size_t na = t.atoms().size(), nt = t.terms().size();
  std::vector<char> at(na), af(na), aw(na), kv(nt), anyv(nt);
  std::set<std::pair<TermId, ObjectId>> vals;
  const auto& init = t.initial();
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
  std::vector<char> reached(actions.size());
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
