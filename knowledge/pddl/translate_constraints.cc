// Exactly-one sets as Kx sets or constraints, and the knowledge-only inference actions.
#include "knowledge/pddl/translate_internal.h"

#include <fmt/core.h>

#include <set>

namespace kvp::pddl::translate_detail {

// Exactly-one sets become Kx sets, except over static atoms when clause propagation or another
// such set infers one of their atoms: a Kf effect on an atom retires the Kx sets it is in
// (knowledge/semantics.cc), so an inference action would silently disable them. Those sets
// (and more, by TranslateOptions::exactly_one) are kept as constraints instead: inference
// actions for "at most one" and "at least one", guarded for a set over changing atoms by a
// validity atom that every action touching the set makes known false.
void Translator::exactly_one_sets() {
  using E = TranslateOptions::ExactlyOne;
  std::vector<const std::vector<GroundLiteral>*> sets;
  for (const auto& o : t_.oneof) sets.push_back(&o);
  for (const auto& o : extra_kx_) sets.push_back(&o);
  auto is_static = [&](const std::vector<GroundLiteral>& set) {
    for (const GroundLiteral& l : set) {
      if (changes_[static_cast<std::size_t>(l.atom)]) return false;
    }
    return true;
  };
  std::vector<bool> inferred(t_.num_atoms(), false);
  for (std::size_t i : propagated_) {
    for (const GroundLiteral& l : t_.clauses[i]) inferred[static_cast<std::size_t>(l.atom)] = true;
  }
  std::vector<bool> convert(sets.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      if (convert[k] || sets[k]->size() < 2) continue;
      const bool fixed = is_static(*sets[k]);
      bool needed = options_.exactly_one == E::kAllAsConstraints ||
                    (fixed && options_.exactly_one == E::kStaticAsConstraints);
      for (const GroundLiteral& l : *sets[k]) {
        needed = needed || (fixed && inferred[static_cast<std::size_t>(l.atom)]);
      }
      if (!needed) continue;
      convert[k] = true;
      changed = true;
      for (const GroundLiteral& l : *sets[k]) inferred[static_cast<std::size_t>(l.atom)] = true;
    }
  }
  invalidates_.assign(t_.actions.size(), {});
  // A Kx set (or a guarded constraint set) over atoms that an action changes is retired by
  // that action: what it still told about the other atoms is lost.
  std::size_t changing = 0;
  for (const auto* set : sets) changing += set->size() >= 2 && !is_static(*set) ? 1 : 0;
  if (changing > 0) {
    out_.incomplete.push_back(fmt::format(
        "{} exactly-one sets over atoms that actions change (a change forgets the set)", changing));
  }
  // Kx inference (knowledge/semantics.cc) is unit propagation per set: complete for disjoint
  // sets, not for sets that share atoms.
  std::vector<int> sets_of_atom(t_.num_atoms(), 0);
  std::size_t shared = 0;
  for (const auto* set : sets) {
    if (set->size() < 2) continue;
    for (const GroundLiteral& l : *set) {
      if (++sets_of_atom[static_cast<std::size_t>(l.atom)] == 2) ++shared;
    }
  }
  if (shared > 0) {
    out_.incomplete.push_back(fmt::format(
        "{} atoms in more than one exactly-one set (reasoned about by unit propagation only)",
        shared));
  }
  for (std::size_t k = 0; k < sets.size(); ++k) {
    if (convert[k]) {
      kn::AtomId valid = -1;
      if (!is_static(*sets[k])) {
        valid = b_.atom(fmt::format("valid[oneof{}]", exactly_one_constraints_.size()), {});
        b_.init_atom(valid, true);
        std::set<int> atoms;
        for (const GroundLiteral& l : *sets[k]) atoms.insert(l.atom);
        for (std::size_t ai = 0; ai < t_.actions.size(); ++ai) {
          bool touches = false;
          for (const GroundEffect& e : t_.actions[ai].effects) {
            for (const auto* list : {&e.add, &e.del}) {
              for (int atom : *list) touches = touches || atoms.contains(atom);
            }
          }
          if (touches) invalidates_[ai].push_back(valid);
        }
      }
      exactly_one_constraints_.push_back(*sets[k]);
      validity_.push_back(valid);
      continue;
    }
    kn::KxSet kx;
    for (const GroundLiteral& l : *sets[k]) {
      kx.literals.emplace_back(atom_[static_cast<std::size_t>(l.atom)], l.positive);
    }
    b_.add_kx(std::move(kx));
  }
}

// A clause l1 | ... | ln over static atoms holds in every state. For each i, an inference
// action "K(!lj) for every j != i, and li not known => add(Kf, li)" is unit propagation on the
// knowledge state; it changes no world atom, so a plan step of it is knowledge-only (left out
// of PDDL plans, Translation::kNoSource). Sound; as complete as unit propagation.
void Translator::propagation_actions() {
  auto mark_inference = [&](kn::GroundAction& a) {
    if (!options_.inference_as_closure) return;
    a.automatic = true;
    a.cost = 0;  // free in the relaxation too: the planner applies it without a step
  };
  std::size_t made = 0;
  // Ex falso: knowledge under which a kept constraint is false describes no world state (the
  // inferred literals are entailed by :init and the observations), so the branch that led
  // there cannot happen at execution; an inference action declares the goal known there.
  // Without it the planner would have to plan for such impossible outcomes (only Kx
  // contradictions are detected by the knowledge semantics).
  std::vector<kn::Effect> goal_effects;
  if (options_.ex_falso && t_.goal.is_conjunction_of_literals()) {
    std::vector<GroundLiteral> goal;
    t_.goal.collect_literals(goal);
    for (const GroundLiteral& l : goal) {
      const kn::AtomId at = atom_[static_cast<std::size_t>(l.atom)];
      goal_effects.push_back(l.positive ? kn::Effect::add_kf(at) : kn::Effect::add_kf_not(at));
    }
  }
  std::size_t contradictions = 0;
  auto add_contradiction = [&](std::string name, std::vector<kn::Condition> pre) {
    if (goal_effects.empty()) return;
    kn::GroundAction a;
    a.name = std::move(name);
    a.pre = std::move(pre);
    a.effects = goal_effects;
    a.in_relaxation = options_.ex_falso_in_heuristic;
    mark_inference(a);
    b_.add_action(std::move(a));
    out_.source_action.push_back(Translation::kNoSource);
    ++contradictions;
  };
  for (std::size_t i : propagated_) {
    std::vector<kn::Condition> all_false;
    for (const GroundLiteral& l : t_.clauses[i]) all_false.push_back(k_of(negate(l), atom_));
    add_contradiction(fmt::format("infer[clause{}]contradiction", i), std::move(all_false));
  }
  for (std::size_t k = 0; k < exactly_one_constraints_.size(); ++k) {
    const auto& set = exactly_one_constraints_[k];
    std::vector<kn::Condition> guard;
    if (validity_[k] >= 0) guard.push_back(kn::Condition::k(validity_[k]));
    std::vector<kn::Condition> all_false = guard;
    for (const GroundLiteral& l : set) all_false.push_back(k_of(negate(l), atom_));
    add_contradiction(fmt::format("infer[oneof{}]contradiction", k), std::move(all_false));
    for (std::size_t i = 0; i < set.size(); ++i) {
      for (std::size_t j = i + 1; j < set.size(); ++j) {
        std::vector<kn::Condition> two = guard;
        two.push_back(k_of(set[i], atom_));
        two.push_back(k_of(set[j], atom_));
        add_contradiction(fmt::format("infer[oneof{}]contradiction{}-{}", k, i, j), std::move(two));
      }
    }
  }
  if (contradictions > 0) {
    out_.notes.push_back(fmt::format(
        "{} ex-falso actions: where a kept constraint is known false the branch cannot happen",
        contradictions));
  }
  for (std::size_t i : propagated_) {
    const auto& c = t_.clauses[i];
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (sensed_[static_cast<std::size_t>(c[k].atom)]) continue;  // see sensed_
      kn::GroundAction a;
      std::string lit = literal_text(c[k]);
      for (char& ch : lit) {
        if (ch == ' ') ch = '_';
      }
      a.name = fmt::format("infer[clause{}]{}", i, lit);
      for (std::size_t j = 0; j < c.size(); ++j) {
        if (j != k) a.pre.push_back(k_of(negate(c[j]), atom_));
      }
      a.pre.push_back(kn::Condition{c[k].positive ? kn::CondKind::kNotK : kn::CondKind::kNotKNot,
                                    atom_[static_cast<std::size_t>(c[k].atom)], kn::kNoObject});
      const kn::AtomId at = atom_[static_cast<std::size_t>(c[k].atom)];
      a.effects.push_back(c[k].positive ? kn::Effect::add_kf(at) : kn::Effect::add_kf_not(at));
      mark_inference(a);
      b_.add_action(std::move(a));
      out_.source_action.push_back(Translation::kNoSource);
      ++made;
    }
  }
  // Exactly one of l1..ln: "K(li) => K(!lj) for every j != i" and "K(!lj) for every j != i,
  // li not known => K(li)".
  std::size_t made_exactly_one = 0;
  for (std::size_t k = 0; k < exactly_one_constraints_.size(); ++k) {
    const auto& set = exactly_one_constraints_[k];
    for (std::size_t i = 0; i < set.size(); ++i) {
      std::string lit = literal_text(set[i]);
      for (char& ch : lit) {
        if (ch == ' ') ch = '_';
      }
      kn::GroundAction most;
      most.name = fmt::format("infer[oneof{}]others-false-given{}", k, lit);
      most.pre.push_back(k_of(set[i], atom_));
      kn::GroundAction least;
      least.name = fmt::format("infer[oneof{}]{}", k, lit);
      if (validity_[k] >= 0) {
        most.pre.push_back(kn::Condition::k(validity_[k]));
        least.pre.push_back(kn::Condition::k(validity_[k]));
      }
      for (std::size_t j = 0; j < set.size(); ++j) {
        if (j == i) continue;
        least.pre.push_back(k_of(negate(set[j]), atom_));
        if (sensed_[static_cast<std::size_t>(set[j].atom)]) continue;  // see sensed_
        const kn::AtomId at = atom_[static_cast<std::size_t>(set[j].atom)];
        most.effects.push_back(set[j].positive ? kn::Effect::add_kf_not(at)
                                               : kn::Effect::add_kf(at));
      }
      least.pre.push_back(
          kn::Condition{set[i].positive ? kn::CondKind::kNotK : kn::CondKind::kNotKNot,
                        atom_[static_cast<std::size_t>(set[i].atom)], kn::kNoObject});
      const kn::AtomId at = atom_[static_cast<std::size_t>(set[i].atom)];
      least.effects.push_back(set[i].positive ? kn::Effect::add_kf(at)
                                              : kn::Effect::add_kf_not(at));
      for (kn::GroundAction* a : {&most, &least}) {
        if (a == &most && most.effects.empty()) continue;
        if (a == &least && sensed_[static_cast<std::size_t>(set[i].atom)]) continue;
        mark_inference(*a);
        b_.add_action(std::move(*a));
        out_.source_action.push_back(Translation::kNoSource);
        ++made_exactly_one;
      }
    }
  }
  if (made_exactly_one > 0) {
    out_.notes.push_back(
        fmt::format("{} exactly-one sets kept as constraints instead of Kx sets: {} "
                    "inference actions",
                    exactly_one_constraints_.size(), made_exactly_one));
  }
  if (made > 0) {
    const Location w = t_.clause_where[propagated_[0]];
    out_.notes.push_back(fmt::format(
        "{} general :init clauses over static atoms kept as constraints: {} unit-propagation "
        "(inference) actions, first clause {} at {}:{}:{}",
        propagated_.size(), made, clause_text(t_.clauses[propagated_[0]]), t_.problem_file, w.line,
        w.column));
    // Unit propagation is not complete for general clauses, and sensed atoms are never
    // inferred (see sensed_).
    out_.incomplete.push_back(fmt::format(
        "{} general :init clauses reasoned about by unit propagation only", propagated_.size()));
  }
}

}  // namespace kvp::pddl::translate_detail
