#pragma once
/// @file
/// A grounded contingent planning task: the output of ground() (grounder.h).
///
/// Atoms are dense ids 0..atoms.size()-1. The initial belief is: atoms in `init_true` are true,
/// atoms in `unknown` may be either, every other atom is false; additionally every `oneof`
/// (exactly one literal holds) and every `clauses` entry (at least one holds) must hold. Atoms
/// of static predicates whose value is known were folded into conditions while grounding, so
/// they do not appear. Plain value type; no internal pointers, safe to copy and to read from
/// several threads.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "knowledge/pddl/error.h"

namespace kvp::pddl {

struct GroundLiteral {
  int atom = 0;
  bool positive = true;
  friend bool operator==(const GroundLiteral&, const GroundLiteral&) = default;
};

/// A condition over ground atoms in negation normal form.
struct GroundFormula {
  enum class Kind { kTrue, kFalse, kLiteral, kAnd, kOr };
  Kind kind = Kind::kTrue;
  GroundLiteral literal;                ///< For kLiteral.
  std::vector<GroundFormula> children;  ///< For kAnd / kOr (at least two after simplification).

  /// Evaluates on a state given as one bool per atom.
  [[nodiscard]] bool holds(const std::vector<bool>& state) const;
  /// True when this is kTrue, a literal, or a conjunction of literals (what Kf queries express).
  [[nodiscard]] bool is_conjunction_of_literals() const;
  /// Collects the literals of a conjunction of literals (precondition: is_conjunction_of_literals).
  void collect_literals(std::vector<GroundLiteral>& out) const;
};

/// One conditional effect: when `condition` holds before the action, `del` then `add` are
/// applied (so an atom both added and deleted ends up true, as in PDDL).
struct GroundEffect {
  GroundFormula condition;  ///< kTrue for an unconditional effect.
  std::vector<int> add;
  std::vector<int> del;
};

struct GroundAction {
  std::string name;               ///< Schema name, lower case.
  std::vector<std::string> args;  ///< Object names, lower case.
  int schema = 0;                 ///< Index of the schema in Domain::actions.
  GroundFormula precondition;
  std::vector<GroundEffect> effects;
  std::optional<int> observe;  ///< Sensed atom (value read after the effects), if a sensing action.
  Location where;              ///< Position of its schema `(:action` in the domain file.

  /// "(name a1 a2)".
  [[nodiscard]] std::string label() const;
};

struct GroundingStats {
  std::size_t schemas = 0;
  std::size_t static_predicates = 0;
  std::size_t bindings_tried = 0;  ///< Complete parameter bindings considered.
  std::size_t reachability_passes = 0;
};

/// An object of the task with its declared type.
struct GroundObject {
  std::string name;
  std::string type;
};

/// The parts of a ground atom: predicate and argument names.
struct GroundAtomParts {
  std::string predicate;
  std::vector<std::string> args;
};

struct GroundTask {
  std::string domain_name;
  std::string problem_name;
  std::string domain_file;  ///< As given to the loader; used in messages.
  std::string problem_file;
  std::vector<GroundObject> objects;    ///< Domain constants, then problem objects.
  std::vector<std::string> atom_names;  ///< "(pred a b)", indexed by atom id.
  std::vector<GroundAtomParts> atoms;   ///< Same atoms, as parts.
  std::vector<GroundAction> actions;
  std::vector<int> init_true;                       ///< Atoms known true initially.
  std::vector<int> unknown;                         ///< Atoms whose initial value is unknown.
  std::vector<std::vector<GroundLiteral>> oneof;    ///< Exactly one literal of each holds.
  std::vector<std::vector<GroundLiteral>> clauses;  ///< At least one literal of each holds.
  std::vector<Location> oneof_where;                ///< Source position of each oneof.
  std::vector<Location> clause_where;               ///< Source position of each clause.
  GroundFormula goal;
  Location goal_where;  ///< Position of the goal formula in the problem file.
  GroundingStats stats;

  [[nodiscard]] std::size_t num_atoms() const { return atom_names.size(); }
  /// Index of the ground action `name args...` (lower-case names), if it exists.
  [[nodiscard]] std::optional<std::size_t> find_action(std::string_view name,
                                                       const std::vector<std::string>& args) const;
  /// Id of the atom printed as `name` ("(pred a b)"), if it exists.
  [[nodiscard]] std::optional<int> find_atom(std::string_view name) const;
  /// Rebuilds the lookup indices; called by the grounder, and needed after editing actions
  /// or atoms by hand.
  void build_indices();

 private:
  std::unordered_map<std::string, std::size_t> action_index_;
  std::unordered_map<std::string, int> atom_index_;
};

}  // namespace kvp::pddl
