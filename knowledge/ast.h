#pragma once
/// @file
/// Surface syntax tree of the PKS-style language, as parsed (knowledge/parser.h). Names are not
/// resolved here: the compiler (knowledge/compile.h) checks symbols, arities and types and
/// grounds the result into a Task (knowledge/task.h).

#include <optional>
#include <string>
#include <vector>

namespace kvp::knowledge::ast {

/// 1-based source position.
struct Loc {
  int line = 0;
  int column = 0;
};

/// `?var : type`
struct Param {
  std::string var;  ///< with the leading '?'
  std::string type;
  Loc loc;
  Loc type_loc;
};

/// A variable (`?x`), a constant (`box1`) or an application (`f(a, ?x)`, `handEmpty`).
struct Term {
  bool is_var = false;
  std::string name;
  std::vector<Term> args;
  Loc loc;
};

/// The argument of `K(...)`: `p(args)`, `!p(args)`, `f(args) = t` or `f(args) != t`.
struct Literal {
  bool negated = false;       ///< `!p(...)`
  Term atom;                  ///< predicate application, or the function term of an equality
  std::optional<Term> value;  ///< right-hand side of `=` (function equality)
  Loc loc;
};

struct Formula {
  enum class Kind {
    kTrue,        ///< `true`
    kK,           ///< K(lit)
    kNotK,        ///< !K(lit)
    kKw,          ///< Kw(lit) (atom, or function equality)
    kNotKw,       ///< !Kw(lit)
    kKv,          ///< Kv(term)
    kNotKv,       ///< !Kv(term)
    kExtern,      ///< extern(p(args))
    kExternStar,  ///< extern*(p(args))
    kEq,          ///< term = term (parameters/constants, decided when grounding)
    kNeq,         ///< term != term
    kAnd,         ///< children
    kForallK,     ///< forallK(vars) (children[0] => children[1]) or forallK(vars) (children[0])
  };
  Kind kind = Kind::kTrue;
  Literal lit;                    ///< kK, kNotK, kKw, kNotKw
  Term term;                      ///< kKv, kNotKv, kExtern*, kEq/kNeq left side
  Term rhs;                       ///< kEq/kNeq right side
  std::vector<Formula> children;  ///< kAnd; kForallK: [antecedent, consequent] or [body]
  std::vector<Param> vars;        ///< kForallK
  Loc loc;
};

struct Effect {
  enum class Kind {
    kAdd,     ///< add(db, lit)
    kDel,     ///< del(db, lit)
    kWhen,    ///< cond => body
    kForall,  ///< forall(vars) body
  };
  Kind kind = Kind::kAdd;
  std::string db;  ///< "Kf", "Kw" or "Kv"
  Loc db_loc;
  Literal lit;  ///< for Kv only `lit.atom` (a function term) is used
  Formula cond;
  std::vector<Param> vars;
  std::vector<Effect> body;
  Loc loc;
};

struct Action {
  std::string name;
  std::vector<Param> params;
  Formula pre;
  std::vector<Effect> effects;
  Loc loc;
};

/// Predicate, extern or function declaration (`value_type` only for functions).
struct Decl {
  std::string name;
  std::vector<Param> params;
  std::string value_type;
  Loc loc;
  Loc value_type_loc;
};

struct Constant {
  std::string name;
  std::string type;
  Loc loc;
  Loc type_loc;
};

struct Domain {
  std::string file;
  std::string name;
  Loc loc;
  std::vector<std::pair<std::string, Loc>> types;
  std::vector<Decl> predicates;
  std::vector<Decl> functions;
  std::vector<Decl> externs;
  std::vector<Constant> constants;
  std::vector<Action> actions;
};

struct InitItem {
  enum class Kind { kK, kKw, kKv, kKx };
  Kind kind = Kind::kK;
  std::vector<Literal> lits;  ///< kK, kKw: one; kKx: two or more
  Term term;                  ///< kKv
  Loc loc;
};

/// Oracle rule of the symbolic oracle: `p(args) = true|false [when formula] [payload "text"]`,
/// args may be `?vars` (wildcards typed by the extern's declaration).
struct OracleRule {
  Term atom;
  bool value = true;
  std::optional<Formula> when;
  std::string payload;
  Loc loc;
};

struct Problem {
  std::string file;
  std::string name;
  std::string domain_name;
  Loc loc;
  Loc domain_loc;
  std::vector<Constant> objects;
  std::vector<InitItem> init;
  Formula goal;
  bool has_goal = false;
  std::vector<OracleRule> oracle;
  bool oracle_default = true;
};

}  // namespace kvp::knowledge::ast
