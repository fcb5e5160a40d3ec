// Planner: lasting goals searched one at a time, and what each goal tier's searches may touch.
//
// Why (tests/bench/README.md, "Issue 16, part 8"): in colorballs every goal `trashed(o)` is
// one tier, so each search plans for all balls at once: it picks every ball up, then senses
// their colours interleaved, and the states where a stage ends differ in what is known of
// every held ball (colorballs-03-4: 716 distinct states after the first trash, 13365 plan
// nodes). One goal per tier, and searches that only sense and move what their tier's goals
// depend on, make each stage end in one of the 4 bin cells with nothing else learnt that a
// later search reads, so the later stages' sub-plans are reused from every branch.
#include <algorithm>

#include "knowledge/planner_internal.h"

namespace kvp::knowledge::planner_internal {

// True when no step can make a goal unknown again once it is known: every goal is a K(p)
// query on an atom outside any Kx set, and no action deletes K(p) or adds K(!p). Then a goal
// reached by an earlier search stays reached, so searching goals one at a time never has to
// undo an earlier one (goals like on(a, b) in stacking can be undone: not lasting).
bool Planner::lasting_goals() const {
  if (!task_.goal_foralls().empty() || task_.goal().size() < 2) return false;
  std::vector<char> goal_atom(task_.num_atoms(), 0);
  for (const Condition& c : task_.goal()) {
    if (c.kind != CondKind::kK) return false;
    goal_atom[c.id] = 1;
  }
  for (const KxSet& set : task_.kx_sets())
    for (auto [a, pos] : set.literals)
      if (goal_atom[a]) return false;
  auto undoes = [&](const std::vector<Effect>& effects) {
    for (const Effect& e : effects)
      if ((e.kind == EffectKind::kDelKf || e.kind == EffectKind::kAddKfNot) && goal_atom[e.id])
        return true;
    return false;
  };
  for (const GroundAction& a : task_.actions()) {
    if (!a.foralls.empty() || undoes(a.effects)) return false;
    for (const auto& ce : a.conditional)
      if (undoes(ce.effects)) return false;
  }
  return true;
}

// Whether the relevance below covers everything a search reads: atom queries only (no
// externs, terms or quantified conditions, whose footprints it does not follow).
bool Planner::tier_relevance_sound() const {
  auto atoms_only = [](const Conds& cs) {
    return std::all_of(cs.begin(), cs.end(), [](const Condition& c) { return c.is_atom_query(); });
  };
  if (!task_.goal_foralls().empty() || !atoms_only(task_.goal())) return false;
  for (const GroundAction& a : task_.actions()) {
    if (!a.foralls.empty() || !atoms_only(a.pre)) return false;
    for (const Effect& e : a.effects)
      if (!e.on_atom()) return false;
    for (const auto& ce : a.conditional) {
      if (!atoms_only(ce.condition)) return false;
      for (const Effect& e : ce.effects)
        if (!e.on_atom()) return false;
    }
  }
  return true;
}

// Backward relevance from `goal`: an atom is relevant if the goal reads it, if an action that
// changes a relevant atom reads it, or if it shares a Kx set with a relevant atom (inference
// changes them together). An action that changes no relevant atom changes nothing that any
// action towards the goal reads, so dropping it from a plan keeps the plan valid: a search
// for `goal` needs neither such actions nor branches on irrelevant atoms.
void Planner::goal_relevance(const Conds& goal, std::vector<char>& atoms,
                             std::vector<char>& actions) const {
  atoms.assign(task_.num_atoms(), 0);
  actions.assign(task_.actions().size(), 0);
  auto read = [&](const Conds& cs, bool& changed) {
    for (const Condition& c : cs)
      if (c.is_atom_query() && !atoms[c.id]) atoms[c.id] = changed = 1;
  };
  auto touches = [&](const std::vector<Effect>& effects) {
    return std::any_of(effects.begin(), effects.end(),
                       [&](const Effect& e) { return e.on_atom() && atoms[e.id]; });
  };
  bool changed = false;
  read(goal, changed);
  for (changed = true; changed;) {
    changed = false;
    for (ActionId id = 0; id < static_cast<ActionId>(task_.actions().size()); ++id) {
      if (actions[id]) continue;
      const GroundAction& a = task_.actions()[id];
      bool on = touches(a.effects);
      for (const auto& ce : a.conditional) on = on || touches(ce.effects);
      if (!on) continue;
      actions[id] = 1;
      changed = true;
      read(a.pre, changed);
      for (const auto& ce : a.conditional) read(ce.condition, changed);
    }
    for (const KxSet& set : task_.kx_sets()) {
      bool any = false;
      for (auto [a, pos] : set.literals) any = any || atoms[a];
      if (any)
        for (auto [a, pos] : set.literals)
          if (!atoms[a]) atoms[a] = changed = 1;
    }
  }
}

void Planner::lasting_goals_one_by_one() {
  if (!opt_.lasting_goals_one_by_one || !lasting_goals()) return;
  std::vector<std::vector<int>> one_by_one;
  for (const auto& tier : tiers_)
    for (int g : tier) one_by_one.push_back({g});
  tiers_ = std::move(one_by_one);
}

void Planner::narrow_tiers() {
  branch_atoms_ = &relevant_;
  moves_ = nullptr;
  tier_branch_atoms_.clear();
  tier_actions_.clear();
  // The last tier's searches (the whole goal, also the fallback whose exhaustion marks a state
  // dead) keep every move: only the earlier tiers are narrowed.
  if (!opt_.tier_relevance || tiers_.size() < 2 || !tier_relevance_sound()) return;
  Conds goal;
  for (size_t t = 0; t + 1 < tiers_.size(); ++t) {
    for (int g : tiers_[t]) goal.push_back(task_.goal()[g]);
    std::vector<char> atoms, actions;
    goal_relevance(goal, atoms, actions);
    for (size_t a = 0; a < atoms.size(); ++a) atoms[a] = atoms[a] && relevant_[a];
    tier_branch_atoms_.push_back(std::move(atoms));
    tier_actions_.push_back(std::move(actions));
  }
}

void Planner::use_tier(int tier) {
  const bool narrowed = tier >= 0 && tier < static_cast<int>(tier_actions_.size());
  branch_atoms_ = narrowed ? &tier_branch_atoms_[tier] : &relevant_;
  moves_ = narrowed ? &tier_actions_[tier] : nullptr;
}

}  // namespace kvp::knowledge::planner_internal
