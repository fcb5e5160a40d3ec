// Planner: reuse conditions in tasks whose knowledge only grows in places: knowledge no step
// changes (settled, left out of conditions) and the closure under automatic actions (which
// queries survive it, and the regression of those it made true into the rules' premises).
#include "knowledge/planner_internal.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace kvp::knowledge::planner_internal {

// Knowledge that no step changes is only ever added to (by Kx inference and the automatic
// rules, sound inference both), so what the start state knows of such an atom every state of
// the plan knows. Conditions on it hold everywhere and are left out of reuse conditions: in
// wumpus they were most of every condition (the cells known safe along a path), and testing
// them most of the planner's time.
void Planner::settle_atoms(const KnowledgeState& init) {
  settled_.clear();
  step_unsets_.clear();
  if (!reuse_ok_) return;
  std::vector<char> changes(task_.num_atoms(), 0);
  step_unsets_.assign(task_.num_atoms(), 0);
  auto mark = [&](const std::vector<Effect>& effects) {
    for (const Effect& e : effects) {
      if (e.kind == EffectKind::kAddKf || e.kind == EffectKind::kAddKfNot ||
          e.kind == EffectKind::kDelKf || e.kind == EffectKind::kDelKfNot)
        changes[e.id] = 1;
      if (e.kind == EffectKind::kAddKfNot || e.kind == EffectKind::kDelKf) step_unsets_[e.id] = 1;
    }
  };
  for (const auto& a : task_.actions()) {
    if (a.automatic) continue;
    if (!a.foralls.empty()) return;  // effects not listed per atom: settle nothing
    mark(a.effects);
    for (const auto& ce : a.conditional) mark(ce.effects);
  }
  settled_.assign(task_.num_atoms(), 0);
  for (AtomId a = 0; a < static_cast<AtomId>(task_.num_atoms()); ++a)
    if (!changes[a] && init.kf(a) != Truth::kUnknown)
      settled_[a] = init.kf(a) == Truth::kTrue ? 1 : 2;
}

bool Planner::always_holds(const Condition& c) const {
  if (settled_.empty() || !c.is_atom_query() || settled_[c.id] == 0) return false;
  const bool known_true = settled_[c.id] == 1;
  switch (c.kind) {
    case CondKind::kK:
    case CondKind::kNotKNot:
      return known_true;
    case CondKind::kKNot:
    case CondKind::kNotK:
      return !known_true;
    case CondKind::kKw:
      return true;
    default:
      return false;
  }
}

// ---- reuse under the closure (automatic actions) ------------------------------------
//
// With automatic actions, a step leads from s to close(apply(a, s)) and a branch outcome to
// close(branch(s, p, v)). The regression in step_w and branch_w goes through apply() and
// branch() only; what makes it sound under the closure as well:
// - the closure only adds knowledge (Kf of atoms, by the rules' add(Kf) effects), and in a
//   state that a real execution reaches it never contradicts what is known (the rules are
//   sound inference), so every K, K(!) and Kw query that holds before it holds after it;
// - it touches no atom of a Kx component, so a component's state after a step is still a
//   function of its state before (what absorb() pins);
// - a regressed query that the closure could make false (!K, !K(!), !Kw of an atom a rule
//   sets, or an extern one, whose footprint may hold such atoms) is not regressed: the node
//   gets no reuse condition (survives_closure).
// Impossible states, where a rule may overwrite knowledge, are never executed: the
// validator's world states see none of them.

// Whether the rules fit that argument.
bool Planner::closure_keeps_reuse_sound() const {
  for (ActionId id : automatic_) {
    const GroundAction& a = task_.actions()[id];
    if (!a.foralls.empty() || !a.conditional.empty()) return false;
    for (const Effect& e : a.effects)
      if ((e.kind != EffectKind::kAddKf && e.kind != EffectKind::kAddKfNot) ||
          comp_of_atom_[e.id] >= 0)
        return false;
  }
  return true;
}

bool Planner::survives_closure(const Condition& c) const {
  if (automatic_.empty()) return true;
  if (c.is_extern()) return false;
  if (!c.is_atom_query() || !closure_writes_[c.id]) return true;
  return c.kind == CondKind::kK || c.kind == CondKind::kKNot || c.kind == CondKind::kKw;
}

// Regression through the closure. A query of `rest` (the successor's condition, holding in
// close(pre)) that holds in `pre` (the state after the step or branch, before the closure) stays;
// one the closure made true is replaced by the premises of the rule that derived it, and those
// in turn, down to premises that hold in `pre`. Sound because the rules' premises are K / K(!)
// queries (which the closure only makes true) and the closure is a fixpoint: in any state in
// which the premises hold after the step, the rule fires, or its conclusion was known already
// (the !K guard on its own conclusion is the only negative premise allowed). Without it, a
// query learnt by inference after a sensing outcome (wumpus: "safe p3-2" from a breeze) was
// regressed unchanged to the branch, where it does not hold: that node, and every node before
// it, had no reuse condition. False when a query cannot be regressed this way.
bool Planner::regress_closure(const KnowledgeState& before, const KnowledgeState& pre,
                              std::span<const AtomId> touched, Conds& rest,
                              std::vector<int>& comps) {
  if (automatic_.empty() || !opt_.regress_closure) return true;
  bool all_hold = true;
  for (const auto& c : rest) all_hold = all_hold && holds(task_, c, pre, &cache_);
  if (all_hold) return true;
  KnowledgeState closed = pre;
  std::vector<int> fired;
  if (!close_after(before, closed, touched, &fired)) return false;
  // The first rule that concluded each literal (atom, value), in firing order.
  std::unordered_map<int64_t, int> derived_by;
  auto literal_key = [](AtomId a, bool v) { return (static_cast<int64_t>(a) << 1) | (v ? 1 : 0); };
  for (int r : fired)
    for (const Effect& e : task_.actions()[automatic_[r]].effects) {
      const bool v = e.kind == EffectKind::kAddKf;
      if (pre.kf(e.id) != (v ? Truth::kTrue : Truth::kFalse))
        derived_by.try_emplace(literal_key(e.id, v), r);
    }
  Conds out;
  std::vector<Condition> work(rest.begin(), rest.end());
  std::unordered_set<int64_t> expanded;
  while (!work.empty()) {
    const Condition c = work.back();
    work.pop_back();
    if (always_holds(c)) continue;
    if (holds(task_, c, pre, &cache_)) {
      if (c.is_atom_query() && comp_of_atom_[c.id] >= 0 && c.kind != CondKind::kKw &&
          c.kind != CondKind::kNotKw) {
        comps.push_back(comp_of_atom_[c.id]);  // decided by the component, as in absorb()
      } else {
        out.push_back(c);
      }
      continue;
    }
    bool v = false;
    if (c.kind == CondKind::kK) {
      v = true;
    } else if (c.kind == CondKind::kKNot) {
      v = false;
    } else if (c.kind == CondKind::kKw && closed.kf(c.id) != Truth::kUnknown) {
      v = closed.kf(c.id) == Truth::kTrue;
    } else {
      return false;
    }
    const int64_t key = literal_key(c.id, v);
    if (!expanded.insert(key).second) continue;
    auto by = derived_by.find(key);
    if (by == derived_by.end()) return false;
    const GroundAction& rule = task_.actions()[automatic_[by->second]];
    for (const Condition& q : rule.pre) {
      const bool guard = (q.kind == CondKind::kNotK || q.kind == CondKind::kNotKNot) &&
                         std::any_of(rule.effects.begin(), rule.effects.end(),
                                     [&](const Effect& e) { return e.id == q.id; });
      if (guard) continue;
      if (q.kind != CondKind::kK && q.kind != CondKind::kKNot) return false;
      work.push_back(q);
    }
  }
  rest = std::move(out);
  return true;
}

}  // namespace kvp::knowledge::planner_internal
