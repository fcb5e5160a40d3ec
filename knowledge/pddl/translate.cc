#include "knowledge/pddl/translate.h"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;

using Term = std::vector<GroundLiteral>;  // a conjunction of literals
using Dnf = std::vector<Term>;

// DNF of a ground formula, or nullopt when it would exceed `limit` terms.
std::optional<Dnf> to_dnf(const GroundFormula& f, std::size_t limit) {
  using K = GroundFormula::Kind;
  switch (f.kind) {
    case K::kTrue:
      return Dnf{Term{}};
    case K::kFalse:
      return Dnf{};
    case K::kLiteral:
      return Dnf{Term{f.literal}};
    case K::kOr: {
      Dnf out;
      for (const GroundFormula& c : f.children) {
        auto d = to_dnf(c, limit);
        if (!d) return std::nullopt;
        out.insert(out.end(), d->begin(), d->end());
        if (out.size() > limit) return std::nullopt;
      }
      return out;
    }
    case K::kAnd: {
      Dnf out{Term{}};
      for (const GroundFormula& c : f.children) {
        auto d = to_dnf(c, limit);
        if (!d) return std::nullopt;
        Dnf next;
        for (const Term& a : out) {
          for (const Term& b : *d) {
            Term t = a;
            t.insert(t.end(), b.begin(), b.end());
            next.push_back(std::move(t));
            if (next.size() > limit) return std::nullopt;
          }
        }
        out = std::move(next);
      }
      return out;
    }
  }
  return std::nullopt;
}

kn::Condition k_of(const GroundLiteral& l, const std::vector<kn::AtomId>& atom) {
  const kn::AtomId a = atom[static_cast<std::size_t>(l.atom)];
  return l.positive ? kn::Condition::k(a) : kn::Condition::k_not(a);
}
// "l may hold": its negation is not known.
kn::Condition maybe_of(const GroundLiteral& l, const std::vector<kn::AtomId>& atom) {
  const kn::AtomId a = atom[static_cast<std::size_t>(l.atom)];
  return l.positive ? kn::Condition::not_k_not(a) : kn::Condition::not_k(a);
}

int literal_code(const GroundLiteral& l) { return 2 * l.atom + (l.positive ? 1 : 0); }
bool touches_link_atoms(const GroundAction& g, const ObservationLink& l);
GroundLiteral negate(GroundLiteral l) {
  l.positive = !l.positive;
  return l;
}

class Translator {
 public:
  Translator(const GroundTask& task, const TranslateOptions& options)
      : t_(task), options_(options) {}

  std::expected<Translation, Error> run();

 private:
  Error error(Location where, std::string message) const {
    return make_error(t_.problem_file, where, std::move(message));
  }
  std::string literal_text(const GroundLiteral& l) const {
    const std::string& n = t_.atom_names[static_cast<std::size_t>(l.atom)];
    return l.positive ? n : "(not " + n + ")";
  }
  std::string clause_text(const std::vector<GroundLiteral>& c) const {
    std::string s = "(or";
    for (const GroundLiteral& l : c) s += " " + literal_text(l);
    return s + ")";
  }
  std::expected<std::vector<kn::Condition>, Error> conjunction(const GroundFormula& f,
                                                               const std::string& what,
                                                               const Error& where) const;
  std::expected<void, Error> clauses();
  std::expected<void, Error> action(std::size_t index);
  void analyse_unknown();
  void find_links();
  void link_effects(std::size_t index, kn::GroundAction& a) const;
  struct LinkInfo {
    ObservationLink link;
    std::set<std::size_t> establishers;  // actions with the effect (when informed observed)
    std::set<std::size_t> assigners;     // ... and also (when (not informed) (not observed))
  };
  std::vector<LinkInfo> link_info_;
  enum class TermStatus { kContradicted, kImplied, kOpen };
  static TermStatus status(const Term& term, const std::set<int>& pre);
  bool needs_loss(const Term& term, const std::set<int>& pre) const;
  static std::set<int> precondition_codes(const GroundAction& g);

  const GroundTask& t_;
  TranslateOptions options_;
  kn::TaskBuilder b_;
  std::vector<kn::AtomId> atom_;
  std::vector<bool> known_init_;  // atom fixed by a unit clause
  std::vector<bool> init_value_;
  std::vector<std::vector<GroundLiteral>> extra_kx_;  // exactly-one sets made from clauses
  // General clauses over static atoms, kept as constraints: unit-propagation actions.
  std::vector<std::size_t> propagated_;
  // Exactly-one sets (oneofs, then extra_kx_) kept as constraints instead of Kx sets.
  std::vector<std::vector<GroundLiteral>> exactly_one_constraints_;
  std::vector<kn::AtomId> validity_;  // per constraint set: its "still valid" atom, or -1
  std::vector<std::vector<kn::AtomId>> invalidates_;  // per GroundTask action
  std::vector<bool> changes_;  // atoms some effect (conditional or not) adds or deletes
  // Atoms some action senses. Inference actions never make them known: a plan branches on a
  // sensed atom (it is Kw), and a sub-plan reused where the atom was inferred rather than
  // observed would branch on a value the executor never saw (the validator rejects that).
  // The executor learns them by sensing; what they would tell is still inferred from them.
  std::vector<bool> sensed_;
  void exactly_one_sets();
  bool knowledge_noop(const GroundAction& g) const;
  void propagation_actions();
  // Atoms that may be unknown in some reachable knowledge state: initially unknown, or the
  // target of a knowledge-loss effect (fixpoint in analyse_unknown()).
  std::vector<bool> may_be_unknown_;
  Translation out_;
  std::size_t approximated_effects_ = 0;
  std::string first_approximated_;
};

std::expected<std::vector<kn::Condition>, Error> Translator::conjunction(const GroundFormula& f,
                                                                         const std::string& what,
                                                                         const Error& where) const {
  std::vector<kn::Condition> out;
  if (f.kind == GroundFormula::Kind::kFalse)
    return std::vector<kn::Condition>{kn::Condition::never()};
  if (!f.is_conjunction_of_literals()) {
    Error e = where;
    e.message = fmt::format(
        "{} is not a conjunction of literals; the knowledge level has no disjunctive queries",
        what);
    return std::unexpected(std::move(e));
  }
  std::vector<GroundLiteral> lits;
  f.collect_literals(lits);
  for (const GroundLiteral& l : lits) out.push_back(k_of(l, atom_));
  return out;
}

std::expected<void, Error> Translator::clauses() {
  std::set<std::pair<int, int>> binary;
  for (const auto& c : t_.clauses) {
    if (c.size() == 2) {
      const int x = literal_code(c[0]), y = literal_code(c[1]);
      binary.emplace(std::min(x, y), std::max(x, y));
    }
  }
  auto exclusive = [&](const GroundLiteral& a, const GroundLiteral& b) {
    const int x = literal_code(negate(a)), y = literal_code(negate(b));
    return binary.contains({std::min(x, y), std::max(x, y)});
  };
  // Exactly-one sets known so far (oneofs, then Kx sets made from clauses), to recognise the
  // clauses they imply. Exactly one of {x, y} is also exactly one of {not x, not y}.
  std::vector<std::set<int>> exactly_one;
  auto add_exactly_one = [&](const std::vector<GroundLiteral>& lits) {
    std::set<int> set;
    for (const GroundLiteral& l : lits) set.insert(literal_code(l));
    exactly_one.push_back(set);
    if (lits.size() == 2) {
      exactly_one.push_back({literal_code(negate(lits[0])), literal_code(negate(lits[1]))});
    }
  };
  for (const auto& o : t_.oneof) add_exactly_one(o);
  auto implied_by_exactly_one = [&](const std::vector<GroundLiteral>& c) {
    std::set<int> lits;
    for (const GroundLiteral& l : c) lits.insert(literal_code(l));
    for (const auto& set : exactly_one) {
      // "at least one of" a superset of the set's literals is implied by it ...
      if (std::includes(lits.begin(), lits.end(), set.begin(), set.end())) return true;
      // ... and so is "not both" of two of its literals.
      if (c.size() == 2 && set.contains(literal_code(negate(c[0]))) &&
          set.contains(literal_code(negate(c[1])))) {
        return true;
      }
    }
    return false;
  };
  std::vector<bool> used(t_.clauses.size(), false);
  std::size_t as_kx = 0, as_known = 0, implied = 0;
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    const auto& c = t_.clauses[i];
    if (c.size() == 1) {
      const auto a = static_cast<std::size_t>(c[0].atom);
      if (known_init_[a] && init_value_[a] != c[0].positive) {
        return std::unexpected(error(
            t_.clause_where[i],
            fmt::format("the :init clause {} is false in every initial state (each literal is "
                        "known false)",
                        clause_text(c))));
      }
      known_init_[a] = true;
      init_value_[a] = c[0].positive;
      used[i] = true;
      ++as_known;
      continue;
    }
    if (implied_by_exactly_one(c)) {
      used[i] = true;
      ++implied;
      continue;
    }
    bool pairwise = true;
    for (std::size_t x = 0; x < c.size() && pairwise; ++x) {
      for (std::size_t y = x + 1; y < c.size() && pairwise; ++y) pairwise = exclusive(c[x], c[y]);
    }
    if (!pairwise) continue;
    extra_kx_.push_back(c);
    add_exactly_one(c);
    used[i] = true;
    ++as_kx;
  }
  // Binary "not both" clauses seen before the Kx set that implies them.
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    if (!used[i] && implied_by_exactly_one(t_.clauses[i])) {
      used[i] = true;
      ++implied;
    }
  }
  if (as_kx + as_known + implied > 0) {
    out_.notes.push_back(fmt::format(
        "{} :init clauses expressed exactly: {} as Kx sets, {} as known literals, {} implied "
        "by oneof/Kx",
        as_kx + as_known + implied, as_kx, as_known, implied));
  }
  // Unit propagation of the remaining clauses over the known initial literals (sound for any
  // clause: they all hold initially): satisfied clauses are redundant, a clause with one
  // literal left fixes it, a clause with none left contradicts :init.
  auto lit_value = [&](const GroundLiteral& l) -> int {  // 1 true, 0 false, -1 unknown
    const auto a = static_cast<std::size_t>(l.atom);
    if (!known_init_[a]) return -1;
    return init_value_[a] == l.positive ? 1 : 0;
  };
  std::size_t unit_propagated = 0, satisfied = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
      if (used[i]) continue;
      int open = 0;
      const GroundLiteral* last = nullptr;
      bool sat = false;
      for (const GroundLiteral& l : t_.clauses[i]) {
        const int v = lit_value(l);
        if (v == 1) sat = true;
        if (v == -1) {
          ++open;
          last = &l;
        }
      }
      if (sat) {
        used[i] = true;
        ++satisfied;
        continue;
      }
      if (open == 0) {
        return std::unexpected(error(
            t_.clause_where[i],
            fmt::format("the :init clause {} is false in every initial state (each literal is "
                        "known false)",
                        clause_text(t_.clauses[i]))));
      }
      if (open == 1) {
        known_init_[static_cast<std::size_t>(last->atom)] = true;
        init_value_[static_cast<std::size_t>(last->atom)] = last->positive;
        used[i] = true;
        changed = true;
        ++unit_propagated;
      }
    }
  }
  if (unit_propagated + satisfied > 0) {
    out_.notes.push_back(fmt::format(
        "{} :init clauses decided by unit propagation over the known literals: {} fixed a "
        "literal, {} already satisfied",
        unit_propagated + satisfied, unit_propagated, satisfied));
  }
  // A clause over atoms that some effect changes may stop holding after an action, so it
  // cannot be kept as a constraint of every state.
  const std::vector<bool>& changes = changes_;
  std::size_t left = 0, first = 0, fluent = 0, first_fluent = 0;
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    if (used[i]) continue;
    if (left++ == 0) first = i;
    bool is_static = true;
    for (const GroundLiteral& l : t_.clauses[i]) {
      is_static = is_static && !changes[static_cast<std::size_t>(l.atom)];
    }
    if (!is_static && fluent++ == 0) first_fluent = i;
  }
  if (left == 0) return {};
  if (options_.clauses == TranslateOptions::Clauses::kReject) {
    return std::unexpected(error(
        t_.clause_where[first],
        fmt::format("{} of the {} :init clauses are general disjunctions, which the knowledge "
                    "level cannot express (first: {}); rerun with clauses propagated (static "
                    "clauses) or weakened (dropped: sound, incomplete)",
                    left, t_.clauses.size(), clause_text(t_.clauses[first]))));
  }
  if (fluent > 0 && options_.clauses == TranslateOptions::Clauses::kPropagate) {
    return std::unexpected(error(
        t_.clause_where[first_fluent],
        fmt::format("{} of the {} :init clauses are general disjunctions over atoms that "
                    "actions change (first: {}); only clauses over static atoms can be kept as "
                    "constraints; rerun with clauses weakened to drop them (sound, incomplete)",
                    fluent, t_.clauses.size(), clause_text(t_.clauses[first_fluent]))));
  }
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    if (used[i]) continue;
    bool is_static = true;
    for (const GroundLiteral& l : t_.clauses[i]) {
      is_static = is_static && !changes[static_cast<std::size_t>(l.atom)];
    }
    if (is_static) {
      propagated_.push_back(i);
    } else {
      ++dropped;
    }
  }
  if (dropped > 0) {
    const Location w = t_.clause_where[first_fluent];
    out_.notes.push_back(fmt::format(
        "{} :init clauses over changing atoms dropped (weakened: sound, incomplete), first {} "
        "at {}:{}:{}",
        dropped, clause_text(t_.clauses[first_fluent]), t_.problem_file, w.line, w.column));
  }
  return {};
}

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
  }
}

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

void Translator::find_links() {
  std::set<int> sensed;
  for (const GroundAction& g : t_.actions) {
    if (g.observe) sensed.insert(*g.observe);
  }
  auto touches = [](const GroundEffect& e, int atom) {
    return std::find(e.add.begin(), e.add.end(), atom) != e.add.end() ||
           std::find(e.del.begin(), e.del.end(), atom) != e.del.end();
  };
  std::map<std::pair<int, int>, std::size_t> index;
  for (std::size_t ai = 0; ai < t_.actions.size(); ++ai) {
    const GroundAction& g = t_.actions[ai];
    for (std::size_t ei = 0; ei < g.effects.size(); ++ei) {
      const GroundEffect& e = g.effects[ei];
      if (e.condition.kind != GroundFormula::Kind::kLiteral || !e.condition.literal.positive) {
        continue;
      }
      const int q = e.condition.literal.atom;
      for (int p : e.add) {
        if (p == q || !sensed.contains(p)) continue;
        // `(when (not q) (not p))` next to it makes the pair an assignment p := q.
        std::optional<std::size_t> partner;
        for (std::size_t other = 0; other < g.effects.size(); ++other) {
          const GroundEffect& o = g.effects[other];
          if (other != ei && o.condition.kind == GroundFormula::Kind::kLiteral &&
              o.condition.literal.atom == q && !o.condition.literal.positive && o.add.empty() &&
              o.del == std::vector<int>{p}) {
            partner = other;
          }
        }
        // Exact only if nothing else in the action touches p or q.
        bool alone = !touches(e, q) && std::find(e.del.begin(), e.del.end(), p) == e.del.end();
        for (std::size_t other = 0; other < g.effects.size() && alone; ++other) {
          if (other != ei && other != partner &&
              (touches(g.effects[other], p) || touches(g.effects[other], q))) {
            alone = false;
          }
        }
        if (!alone) continue;
        auto [it, fresh] = index.emplace(std::make_pair(p, q), link_info_.size());
        if (fresh) {
          LinkInfo info;
          info.link.observed = p;
          info.link.informed = q;
          info.link.link_atom =
              b_.atom(fmt::format("link[{}={}]", t_.atom_names[static_cast<std::size_t>(p)],
                                  t_.atom_names[static_cast<std::size_t>(q)]),
                      {});
          link_info_.push_back(std::move(info));
        }
        (partner ? link_info_[it->second].assigners : link_info_[it->second].establishers)
            .insert(ai);
      }
    }
  }
  for (LinkInfo& l : link_info_) {
    b_.init_atom(l.link.link_atom, false);
    l.link.establishers.assign(l.establishers.begin(), l.establishers.end());
    l.link.assigners.assign(l.assigners.begin(), l.assigners.end());
    out_.links.push_back(l.link);
  }
  if (!link_info_.empty()) {
    out_.notes.push_back(fmt::format(
        "{} observation links: sensing an atom set by (when q p) on a known-false p also "
        "senses q (first: {} tells {})",
        link_info_.size(), t_.atom_names[static_cast<std::size_t>(link_info_[0].link.observed)],
        t_.atom_names[static_cast<std::size_t>(link_info_[0].link.informed)]));
  }
}

bool touches_link_atoms(const GroundAction& g, const ObservationLink& l) {
  for (const GroundEffect& e : g.effects) {
    for (const auto* list : {&e.add, &e.del}) {
      for (int atom : *list) {
        if (atom == l.observed || atom == l.informed) return true;
      }
    }
  }
  return false;
}

void Translator::link_effects(std::size_t index, kn::GroundAction& a) const {
  const GroundAction& g = t_.actions[index];
  for (const LinkInfo& l : link_info_) {
    const kn::AtomId p = atom_[static_cast<std::size_t>(l.link.observed)];
    const kn::AtomId q = atom_[static_cast<std::size_t>(l.link.informed)];
    if (l.assigners.contains(index)) {
      // p := q whatever p was before.
      a.effects.push_back(kn::Effect::add_kf(l.link.link_atom));
    } else if (l.establishers.contains(index)) {
      // p == q afterwards exactly when p was false before (the effect only ever adds p).
      a.conditional.push_back({{kn::Condition::k_not(p)}, {kn::Effect::add_kf(l.link.link_atom)}});
      a.conditional.push_back(
          {{kn::Condition::not_k_not(p)}, {kn::Effect::add_kf_not(l.link.link_atom)}});
    } else if (touches_link_atoms(g, l.link)) {
      // Any change to p or q (even a conditional one) may break p == q.
      a.effects.push_back(kn::Effect::add_kf_not(l.link.link_atom));
    }
    if (g.observe && *g.observe == l.link.observed && !touches_link_atoms(g, l.link)) {
      a.conditional.push_back({{kn::Condition::k(l.link.link_atom)}, {kn::Effect::add_kw(q)}});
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

std::expected<Translation, Error> Translator::run() {
  b_.set_name(t_.problem_name);
  std::unordered_map<std::string, kn::TypeId> types;
  for (const GroundObject& o : t_.objects) {
    auto it = types.find(o.type);
    if (it == types.end()) it = types.emplace(o.type, b_.add_type(o.type)).first;
    b_.add_object(o.name, it->second);
  }
  for (const GroundAtomParts& p : t_.atoms) {
    std::vector<kn::ObjectId> args;
    for (const std::string& a : p.args) args.push_back(*b_.find_object(a));
    atom_.push_back(b_.atom(p.predicate, args));
  }
  changes_.assign(t_.num_atoms(), false);
  for (const GroundAction& g : t_.actions) {
    for (const GroundEffect& e : g.effects) {
      for (const auto* list : {&e.add, &e.del}) {
        for (int atom : *list) changes_[static_cast<std::size_t>(atom)] = true;
      }
    }
  }
  sensed_.assign(t_.num_atoms(), false);
  for (const GroundAction& g : t_.actions) {
    if (g.observe) sensed_[static_cast<std::size_t>(*g.observe)] = true;
  }
  known_init_.assign(t_.num_atoms(), false);
  init_value_.assign(t_.num_atoms(), false);
  for (int a : t_.init_true) {
    known_init_[static_cast<std::size_t>(a)] = true;
    init_value_[static_cast<std::size_t>(a)] = true;
  }
  std::vector<bool> unknown(t_.num_atoms(), false);
  for (int a : t_.unknown) unknown[static_cast<std::size_t>(a)] = true;
  for (std::size_t a = 0; a < t_.num_atoms(); ++a) {
    if (!unknown[a]) known_init_[a] = true;  // not mentioned as uncertain: known (true/false)
  }
  if (auto c = clauses(); !c) return std::unexpected(c.error());
  analyse_unknown();
  for (std::size_t a = 0; a < t_.num_atoms(); ++a) {
    if (known_init_[a]) b_.init_atom(atom_[a], init_value_[a]);
  }
  exactly_one_sets();
  if (options_.observation_links) find_links();
  std::size_t useless = 0;
  for (std::size_t i = 0; i < t_.actions.size(); ++i) {
    if (knowledge_noop(t_.actions[i])) {
      ++useless;
      continue;
    }
    if (auto r = action(i); !r) return std::unexpected(r.error());
  }
  if (useless > 0) {
    out_.notes.push_back(fmt::format(
        "{} actions left out: no effect, and sensing (if at all) an atom that is always known",
        useless));
  }
  propagation_actions();
  if (approximated_effects_ > 0) {
    out_.notes.push_back(fmt::format(
        "{} conditional effects whose condition may be unknown approximated by knowledge loss "
        "(sound, incomplete; first in {})",
        approximated_effects_, first_approximated_));
  }
  auto goal = conjunction(t_.goal, "the goal", error(t_.goal_where, ""));
  if (!goal) return std::unexpected(goal.error());
  for (const kn::Condition& c : *goal) b_.add_goal(c);
  out_.atom_of = atom_;
  out_.task = std::move(b_).build();
  return std::move(out_);
}

}  // namespace

std::expected<Translation, Error> to_knowledge_task(const GroundTask& task,
                                                    const TranslateOptions& options) {
  return Translator(task, options).run();
}

}  // namespace kvp::pddl
