#pragma once
/// @file
/// Internal to the translation (translate.h): the Translator class and the formula and literal
/// helpers shared by the translate*.cc files. Not part of the public interface.
///
/// Where the pieces live:
/// - translate.cc: Translator::run() (the driver), conjunction(), to_knowledge_task();
/// - translate_formulas.cc: to_dnf(), k_of(), maybe_of(), literal_code(), negate();
/// - translate_init_clauses.cc: Translator::clauses() (:init clauses);
/// - translate_constraints.cc: exactly_one_sets(), propagation_actions() (Kx sets and
///   knowledge-only inference actions);
/// - translate_actions.cc: action(), knowledge_noop(), analyse_unknown() and the condition
///   analysis helpers (precondition_codes(), status(), needs_loss());
/// - translate_links.cc: find_links(), link_effects() (observation links).

#include <cstddef>
#include <expected>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "knowledge/pddl/translate.h"

namespace kvp::pddl::translate_detail {

namespace kn = kvp::knowledge;

using Term = std::vector<GroundLiteral>;  // a conjunction of literals
using Dnf = std::vector<Term>;

// DNF of a ground formula, or nullopt when it would exceed `limit` terms.
std::optional<Dnf> to_dnf(const GroundFormula& f, std::size_t limit);

kn::Condition k_of(const GroundLiteral& l, const std::vector<kn::AtomId>& atom);
// "l may hold": its negation is not known.
kn::Condition maybe_of(const GroundLiteral& l, const std::vector<kn::AtomId>& atom);

int literal_code(const GroundLiteral& l);
GroundLiteral negate(GroundLiteral l);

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

}  // namespace kvp::pddl::translate_detail
