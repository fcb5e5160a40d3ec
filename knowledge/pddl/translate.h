#pragma once
/// @file
/// Translation of a ground contingent PDDL task (ground_task.h) onto the knowledge level
/// (knowledge/task.h, PKS semantics).
///
/// The mapping:
/// - every atom not true and not unknown initially is known false (CLG's closed world for
///   known atoms): K(!p); initially true atoms: K(p); unknown atoms: no Kf entry;
/// - `oneof` -> a Kx set (exactly one literal holds);
/// - `(:observe p)` -> add(Kw, p); the action's other effects are kept;
/// - a precondition or goal that is a conjunction of literals -> K(l) for each literal;
/// - an unconditional effect p / (not p) -> add(Kf, p) / add(Kf, !p);
/// - `(when c e)`, c in disjunctive normal form T1 | ... | Tm: for each Ti, one conditional
///   effect `K(l) for l in Ti => e` (exact when c is known), plus, with
///   UncertainEffects::kKnowledgeLoss, one `!K(!l) for l in Ti => forget` (when Ti may hold but
///   is not known, the affected atoms become unknown: del(Kf, !p) for an added p, del(Kf, p)
///   for a deleted p). Deletions apply before additions, so when Ti is known the exact effect
///   wins. This is sound (the knowledge state never claims more than the belief state) but
///   incomplete: the correlation between c and e is lost;
/// - observation links: when an action has `(when q p)` for an observed atom p, and nothing
///   else in it touches p or q, then after it p equals q if p was known false before (or in
///   any case when it also has `(when (not q) (not p))`: p := q). An auxiliary atom tracks
///   this (set by that action, cleared by any other action touching p or q), and sensing p
///   while it holds also gives Kw(q). This is exact, and it is what makes medpks and
///   rocksample solvable at the knowledge level;
/// - `or` clauses of :init: a unit clause is a known literal; a clause whose literals are
///   pairwise exclusive by binary clauses `(or (not li) (not lj))` is a Kx set with them;
///   a clause implied by a oneof over the same literals is dropped; unit propagation over the
///   known initial literals fixes literals and drops satisfied clauses. Any other clause is
///   beyond PKS (no general disjunction). Over static atoms (no effect changes them) it holds
///   in every state, so it is kept as a constraint: for each literal li, a knowledge-only
///   inference action `K(!lj) for all j != i, !K(li) => add(Kf, li)` (unit propagation as
///   facts become known; sound, complete as far as unit propagation goes; source_action is
///   kNoSource). A clause over changing atoms is rejected, or with Clauses::kWeaken dropped,
///   which is sound (less initial knowledge) but incomplete.
/// Nothing is dropped silently: every approximation is listed in Translation::notes, and a
/// rejection names the construct and its source position.

#include <expected>
#include <string>
#include <vector>

#include "knowledge/pddl/error.h"
#include "knowledge/pddl/ground_task.h"
#include "knowledge/task.h"

namespace kvp::pddl {

struct TranslateOptions {
  /// General :init clauses (after Kx sets, implied clauses and unit propagation over the known
  /// literals): kPropagate keeps clauses over static atoms as constraints (unit-propagation
  /// actions) and rejects the others; kWeaken does the same but drops the others (sound,
  /// incomplete, noted); kReject rejects every general clause.
  enum class Clauses { kPropagate, kReject, kWeaken };
  enum class UncertainEffects { kKnowledgeLoss, kReject };
  Clauses clauses = Clauses::kPropagate;
  UncertainEffects uncertain_effects = UncertainEffects::kKnowledgeLoss;
  /// Track observation links (see Translation::links): sound and exact, off only for tests.
  bool observation_links = true;
  /// How exactly-one sets (oneof, or clauses forming one) are expressed. kKx: Kx sets.
  /// kStaticAsConstraints: those over static atoms become knowledge-only inference actions
  /// ("K(li) => K(!lj) for all j != i", "K(!lj) for all j != i => K(li)"). kAllAsConstraints:
  /// every set, a set over changing atoms guarded by an auxiliary "still valid" atom that any
  /// action with an effect on one of its atoms makes known false (what the knowledge semantics
  /// does to a Kx set). Without Kx sets the planner may reuse sub-plans (it cannot with them).
  /// Sets that share an atom with a propagated clause are kept as constraints in any case: a
  /// Kf effect on an atom retires its Kx sets, so an inference would silently disable them.
  enum class ExactlyOne { kKx, kStaticAsConstraints, kAllAsConstraints };
  ExactlyOne exactly_one = ExactlyOne::kKx;
  /// For constraints kept as inference actions: also an action "constraint known false =>
  /// goal known" (such knowledge describes no world state, so the branch that led to it never
  /// happens and needs no plan). Off: the planner plans for those impossible outcomes too.
  bool ex_falso = true;
  /// Whether the ex-falso actions are part of the planner's delete relaxation
  /// (knowledge::GroundAction::in_relaxation). Off (the default): the relaxation, which reaches
  /// both outcomes of every sensing, would otherwise reach the goal by a contradiction next to
  /// any sensing action, and the heuristic would say nothing about the real goal.
  bool ex_falso_in_heuristic = false;
  /// The inference actions of kept constraints (unit propagation, ex falso) are automatic
  /// (knowledge::GroundAction::automatic): the planner closes every state under them instead
  /// of searching them as steps (cost 0 in the relaxation). Off: steps of cost 1, as before.
  bool inference_as_closure = true;
  /// Conditions whose disjunctive normal form has more terms than this are rejected.
  std::size_t max_dnf_terms = 64;
};

/// An observation link (see below): observing `observed` also tells `informed`.
struct ObservationLink {
  int observed = 0;                       ///< GroundTask atom sensed by some `:observe`.
  int informed = 0;                       ///< GroundTask atom whose value it then equals.
  knowledge::AtomId link_atom = -1;       ///< Auxiliary knowledge atom "the link holds".
  std::vector<std::size_t> establishers;  ///< Actions with (when informed observed).
  std::vector<std::size_t> assigners;     ///< ... plus (when (not informed) (not observed)).
};

struct Translation {
  knowledge::Task task;
  /// Observation links (TranslateOptions::observation_links): an effect `(when q p)` applied
  /// while p is known false makes p equal q in the world; until p or q changes, sensing p
  /// also gives Kw(q), so the planner may branch on q after sensing p. The auxiliary atoms
  /// come after the GroundTask's atoms. A plan branching on `informed` must be executed (and
  /// validated, ValidationOptions::branch_sources) with the value observed for `observed`.
  std::vector<ObservationLink> links;
  /// knowledge action id -> GroundTask action index (the same order; actions without any
  /// effect on knowledge, e.g. sensing an atom that is always known, are left out), or
  /// kNoSource for a
  /// knowledge-only inference action (clause propagation, see above): such steps are not PDDL
  /// actions and are left out of a PDDL plan.
  std::vector<std::size_t> source_action;
  static constexpr std::size_t kNoSource = static_cast<std::size_t>(-1);
  /// GroundTask atom id -> knowledge atom id.
  std::vector<knowledge::AtomId> atom_of;
  /// One line per approximation, e.g. "12 conditional effects on possibly unknown conditions
  /// approximated by knowledge loss (first: (switch-on left))".
  std::vector<std::string> notes;
  /// Why the knowledge-level task may have no plan where the PDDL problem has one: one line
  /// per approximation that loses information (knowledge-loss effects, dropped clauses,
  /// clauses kept only as unit propagation, exactly-one sets an action can retire). Empty:
  /// the translation is exact, so an exhausted knowledge-level search proves that no
  /// contingent plan exists. Non-empty: it proves nothing (solve_pddl says "no plan found").
  std::vector<std::string> incomplete;
};

/// Translates `task`. Fails with a located Error when a construct cannot be expressed under
/// the chosen options (disjunctive precondition or goal, a clause beyond PKS, ...).
/// Pure function; thread-safe.
[[nodiscard]] std::expected<Translation, Error> to_knowledge_task(
    const GroundTask& task, const TranslateOptions& options = {});

}  // namespace kvp::pddl
