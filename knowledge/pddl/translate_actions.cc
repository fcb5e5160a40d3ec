// Translation of ground actions: effects, knowledge loss on uncertain conditions, no-op actions.
#include "knowledge/pddl/translate_internal.h"

#include <fmt/core.h>

#include <algorithm>
#include <set>

namespace kvp::pddl::translate_detail {

std::set<int> Translator::precondition_codes(const GroundAction& g) {
  std::set<int> out;
  if (!g.precondition.is_conjunction_of_literals()) return out;
  std::vector<GroundLiteral> lits;
  g.precondition.collect_literals(lits);
  for (const GroundLiteral& l : lits) out.insert(literal_code(l));
  return out;
}

Translator::TermStatus Translator::status(const Term& term, const std::set<int>& pre) {
  bool implied = true;
  for (const GroundLiteral& l : term) {
    if (pre.contains(literal_code(negate(l)))) return TermStatus::kContradicted;
    if (!pre.contains(literal_code(l))) implied = false;
  }
  return implied ? TermStatus::kImplied : TermStatus::kOpen;
}

// A term needs the knowledge-loss effect only when the action may apply while the term is
// neither known true nor known false: not decided by the precondition, and over an atom that
// can be unknown at all.
bool Translator::needs_loss(const Term& term, const std::set<int>& pre) const {
  if (status(term, pre) != TermStatus::kOpen) return false;
  for (const GroundLiteral& l : term) {
    if (may_be_unknown_[static_cast<std::size_t>(l.atom)]) return true;
  }
  return false;
}

void Translator::analyse_unknown() {
  may_be_unknown_.assign(t_.num_atoms(), false);
  for (std::size_t a = 0; a < t_.num_atoms(); ++a) may_be_unknown_[a] = !known_init_[a];
  for (bool changed = true; changed;) {
    changed = false;
    for (const GroundAction& g : t_.actions) {
      const std::set<int> pre = precondition_codes(g);
      for (const GroundEffect& e : g.effects) {
        if (e.condition.kind == GroundFormula::Kind::kTrue) continue;
        auto dnf = to_dnf(e.condition, options_.max_dnf_terms);
        if (!dnf) continue;  // reported by action()
        bool loss = false;
        for (const Term& term : *dnf) loss = loss || needs_loss(term, pre);
        if (!loss) continue;
        for (const auto* list : {&e.add, &e.del}) {
          for (int atom : *list) {
            if (!may_be_unknown_[static_cast<std::size_t>(atom)]) {
              may_be_unknown_[static_cast<std::size_t>(atom)] = true;
              changed = true;
            }
          }
        }
      }
    }
  }
}

// An action that changes no atom and senses nothing that can be unknown changes no knowledge
// state (the observed atom is known initially and nothing ever changes or forgets it): no plan
// needs it, so it is left out (wumpus senses every cell, most of whose stench is known).
bool Translator::knowledge_noop(const GroundAction& g) const {
  for (const GroundEffect& e : g.effects) {
    if (!e.add.empty() || !e.del.empty()) return false;
  }
  if (!g.observe) return true;
  const auto p = static_cast<std::size_t>(*g.observe);
  return !may_be_unknown_[p] && !changes_[p];
}

std::expected<void, Error> Translator::action(std::size_t index) {
  const GroundAction& g = t_.actions[index];
  kn::GroundAction a;
  a.name = g.name;
  for (const std::string& arg : g.args) a.args.push_back(*b_.find_object(arg));
  auto pre = conjunction(g.precondition, "the precondition of " + g.label(),
                         make_error(t_.domain_file, g.where, ""));
  if (!pre) return std::unexpected(pre.error());
  a.pre = std::move(*pre);
  const std::set<int> pre_codes = precondition_codes(g);
  for (const GroundEffect& e : g.effects) {
    std::vector<kn::Effect> exact;
    std::vector<kn::Effect> loss;
    for (int d : e.del) {
      const kn::AtomId at = atom_[static_cast<std::size_t>(d)];
      // PDDL: an atom both added and deleted ends up true.
      if (std::find(e.add.begin(), e.add.end(), d) != e.add.end()) continue;
      exact.push_back(kn::Effect::add_kf_not(at));
      loss.push_back(kn::Effect::del_kf(at));
    }
    for (int ad : e.add) {
      const kn::AtomId at = atom_[static_cast<std::size_t>(ad)];
      exact.push_back(kn::Effect::add_kf(at));
      loss.push_back(kn::Effect::del_kf_not(at));
    }
    if (e.condition.kind == GroundFormula::Kind::kTrue) {
      a.effects.insert(a.effects.end(), exact.begin(), exact.end());
      continue;
    }
    auto dnf = to_dnf(e.condition, options_.max_dnf_terms);
    if (!dnf) {
      return std::unexpected(
          make_error(t_.domain_file, g.where,
                     fmt::format("a conditional effect of {} has a condition with more than {} "
                                 "disjunctive terms",
                                 g.label(), options_.max_dnf_terms)));
    }
    bool approximated = false;
    for (const Term& term : *dnf) {
      if (status(term, pre_codes) == TermStatus::kContradicted) continue;
      kn::ConditionalEffect known;
      for (const GroundLiteral& l : term) known.condition.push_back(k_of(l, atom_));
      known.effects = exact;
      a.conditional.push_back(std::move(known));
      if (!needs_loss(term, pre_codes)) continue;
      if (options_.uncertain_effects == TranslateOptions::UncertainEffects::kReject) {
        return std::unexpected(make_error(
            t_.domain_file, g.where,
            fmt::format("{} has a conditional effect whose condition may be unknown at plan "
                        "time; the knowledge level cannot express its outcome exactly",
                        g.label())));
      }
      kn::ConditionalEffect maybe;
      for (const GroundLiteral& l : term) maybe.condition.push_back(maybe_of(l, atom_));
      maybe.effects = loss;
      a.conditional.push_back(std::move(maybe));
      approximated = true;
    }
    if (!approximated) continue;
    if (approximated_effects_++ == 0) first_approximated_ = g.label();
  }
  for (kn::AtomId valid : invalidates_[index]) a.effects.push_back(kn::Effect::add_kf_not(valid));
  if (g.observe)
    a.effects.push_back(kn::Effect::add_kw(atom_[static_cast<std::size_t>(*g.observe)]));
  link_effects(index, a);
  b_.add_action(std::move(a));
  out_.source_action.push_back(index);
  return {};
}

}  // namespace kvp::pddl::translate_detail
