#pragma once
/// @file
/// The PDDL abstract syntax tree, as parsed, before name checking and grounding.
///
/// Every node carries the Location of its first token; the file name is held once by the
/// enclosing Domain or Problem (`Domain::file`), so a diagnostic for any node is
/// `file:line:column`. All names are lower case (PDDL is case-insensitive). Plain value types:
/// copyable, no sharing, no back pointers.

#include <optional>
#include <string>
#include <vector>

#include "knowledge/pddl/error.h"

namespace kvp::pddl {

/// A variable (`?x`, stored with its `?`) or a constant/object name.
struct Term {
  std::string name;
  bool is_variable = false;
  Location where;
};

/// `(p t1 ... tn)`; the predicate `=` is built in (equality of terms, arity 2).
struct Atom {
  std::string predicate;
  std::vector<Term> args;
  Location where;
};

/// A literal: an atom or its negation.
struct Literal {
  Atom atom;
  bool positive = true;
  Location where;
};

/// A condition (precondition, `when` condition, goal).
struct Formula {
  enum class Kind { kTrue, kAtom, kNot, kAnd, kOr, kImply };
  Kind kind = Kind::kTrue;
  Atom atom;                      ///< For kAtom.
  std::vector<Formula> children;  ///< kNot: 1, kImply: 2 (premise, conclusion), kAnd/kOr: any.
  Location where;
};

/// An effect: a literal, a conjunction, or a conditional effect `(when cond effect)`.
struct Effect {
  enum class Kind { kLiteral, kAnd, kWhen };
  Kind kind = Kind::kAnd;
  Literal literal;               ///< For kLiteral.
  Formula condition;             ///< For kWhen.
  std::vector<Effect> children;  ///< kAnd: any; kWhen: exactly 1 (the conditional effect).
  Location where;
};

/// `name - type` in a parameter, constant or object list. Untyped entries get type "object".
struct TypedName {
  std::string name;
  std::string type = "object";
  Location where;
  Location type_where;  ///< Location of the type token (== where when untyped).
};

/// A type declaration `name - parent`.
struct TypeDecl {
  std::string name;
  std::string parent = "object";
  Location where;
  Location parent_where;
};

struct PredicateDecl {
  std::string name;
  std::vector<TypedName> params;
  Location where;
};

/// An action schema. Sensing actions have `observe` (the CLG `:observe` clause) and may
/// also have a precondition and effects.
struct Action {
  std::string name;
  std::vector<TypedName> params;
  std::optional<Formula> precondition;
  std::optional<Effect> effect;
  std::optional<Atom> observe;
  Location where;
};

struct Domain {
  std::string file;
  std::string name;
  std::vector<std::string> requirements;
  std::vector<TypeDecl> types;
  /// False when the domain has no `(:types ...)` section; every type name used is then
  /// taken as an implicitly declared subtype of `object` (several suite domains rely on it).
  bool has_types_section = false;
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<Action> actions;
  Location where;
};

/// One element of a CLG `:init`: a known literal, `(unknown a)`, `(oneof l1 ... ln)` (exactly
/// one holds) or `(or l1 ... ln)` (at least one holds).
struct InitElement {
  enum class Kind { kLiteral, kUnknown, kOneOf, kOr };
  Kind kind = Kind::kLiteral;
  std::vector<Literal> literals;  ///< kLiteral/kUnknown: exactly one (unknown: positive).
  Location where;
};

struct Problem {
  std::string file;
  std::string name;
  std::string domain_name;
  Location domain_where;
  std::vector<TypedName> objects;
  std::vector<InitElement> init;
  Formula goal;
  /// CLG `:hidden`: the true initial state a simulator would use. Parsed and kept; it plays
  /// no part in planning or validation (which cover every initial state).
  std::vector<Literal> hidden;
  Location where;
};

}  // namespace kvp::pddl
