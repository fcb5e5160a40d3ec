// Compiler: name resolution and type checking of the domain, init, goal and oracle rules.
#include "knowledge/compile_internal.h"

#include <fmt/format.h>

namespace kvp::knowledge::compile_internal {

// ---- checking -------------------------------------------------------------------------

TypeId Compiler::arg_type(const ast::Term& t, const Env& env) const {
  if (t.is_var) {
    auto it = env.find(t.name);
    if (it == env.end()) fail(t.loc, fmt::format("unknown variable '{}'", t.name));
    return it->second;
  }
  if (!t.args.empty() || funcs_.count(t.name))
    fail(t.loc, fmt::format("function term '{}' is not allowed as an argument: bind it to a "
                            "parameter with K({} = ?x)",
                            t.name, t.name));
  auto o = b_.find_object(t.name);
  if (!o) fail(t.loc, fmt::format("unknown constant '{}'", t.name));
  return b_.peek().objects()[*o].type;
}

void Compiler::check_args(const ast::Term& app, const std::vector<TypeId>& params, const Env& env,
                          std::string_view what) const {
  if (app.args.size() != params.size())
    fail(app.loc, fmt::format("{} '{}' takes {} argument{}, given {}", what, app.name,
                              params.size(), params.size() == 1 ? "" : "s", app.args.size()));
  for (size_t i = 0; i < params.size(); ++i) {
    TypeId t = arg_type(app.args[i], env);
    if (t != params[i])
      fail(app.args[i].loc,
           fmt::format("argument {} of '{}' must be of type '{}', but '{}' is of type '{}'", i + 1,
                       app.name, type_name(params[i]), app.args[i].name, type_name(t)));
  }
}

void Compiler::check_predicate(const ast::Term& app, const Env& env) const {
  auto p = preds_.find(app.name);
  if (p != preds_.end()) return check_args(app, p->second.params, env, "predicate");
  if (funcs_.count(app.name))
    fail(app.loc, fmt::format("'{}' is a function: write {}(...) = value", app.name, app.name));
  if (exts_.count(app.name))
    fail(app.loc,
         fmt::format("'{}' is an extern: query it with extern({}(...))", app.name, app.name));
  fail(app.loc, fmt::format("unknown predicate '{}'", app.name));
}

TypeId Compiler::check_function(const ast::Term& app, const Env& env) const {
  auto f = funcs_.find(app.name);
  if (f == funcs_.end()) {
    if (preds_.count(app.name))
      fail(app.loc, fmt::format("'{}' is a predicate, not a function", app.name));
    fail(app.loc, fmt::format("unknown function '{}'", app.name));
  }
  check_args(app, f->second.params, env, "function");
  return f->second.value;
}

void Compiler::check_literal(const ast::Literal& l, const Env& env) const {
  if (l.value) {
    TypeId vt = check_function(l.atom, env);
    TypeId t = arg_type(*l.value, env);
    if (t != vt)
      fail(l.value->loc, fmt::format("'{}' has values of type '{}', but '{}' is of type '{}'",
                                     l.atom.name, type_name(vt), l.value->name, type_name(t)));
  } else {
    check_predicate(l.atom, env);
  }
}

void Compiler::check_formula(const ast::Formula& f, const Env& env, Ctx ctx) const {
  using K = ast::Formula::Kind;
  switch (f.kind) {
    case K::kTrue:
      return;
    case K::kK:
    case K::kNotK:
      return check_literal(f.lit, env);
    case K::kKw:
    case K::kNotKw:
      if (f.lit.value || f.lit.negated)
        fail(f.lit.loc, "Kw takes an atom p(...), not a negation or an equality");
      return check_predicate(f.lit.atom, env);
    case K::kKv:
    case K::kNotKv:
      check_function(f.term, env);
      return;
    case K::kExtern:
    case K::kExternStar: {
      if (ctx == Ctx::kOracle)
        fail(f.loc, "extern queries are not allowed in oracle rule conditions");
      auto e = exts_.find(f.term.name);
      if (e == exts_.end()) {
        if (preds_.count(f.term.name))
          fail(f.term.loc, fmt::format("'{}' is a predicate, not an extern: declare it under "
                                       "'externs:'",
                                       f.term.name));
        fail(f.term.loc, fmt::format("undeclared extern '{}'", f.term.name));
      }
      return check_args(f.term, e->second.params, env, "extern");
    }
    case K::kEq:
    case K::kNeq: {
      TypeId a = arg_type(f.term, env), b = arg_type(f.rhs, env);
      if (a != b)
        fail(f.loc, fmt::format("comparing '{}' of type '{}' with '{}' of type '{}'", f.term.name,
                                type_name(a), f.rhs.name, type_name(b)));
      return;
    }
    case K::kAnd:
      for (const auto& c : f.children) check_formula(c, env, ctx);
      return;
    case K::kForallK: {
      if (ctx == Ctx::kEffectCondition || ctx == Ctx::kOracle || ctx == Ctx::kForallBody)
        fail(f.loc, ctx == Ctx::kForallBody ? "nested forallK is not supported"
                                            : "forallK is not allowed here");
      Env inner = env;
      for (const auto& v : f.vars) {
        if (env.count(v.var)) fail(v.loc, fmt::format("variable '{}' is already bound", v.var));
        inner[v.var] = type(v.type, v.type_loc);
      }
      for (const auto& c : f.children) check_formula(c, inner, Ctx::kForallBody);
      return;
    }
  }
}

void Compiler::check_effect(const ast::Effect& e, Env& env) const {
  using K = ast::Effect::Kind;
  switch (e.kind) {
    case K::kAdd:
    case K::kDel:
      if (e.db == "Kf") return check_literal(e.lit, env);
      if (e.db == "Kw") {
        if (e.lit.value || e.lit.negated)
          fail(e.lit.loc, "Kw effects take an atom p(...), not a negation or an equality");
        return check_predicate(e.lit.atom, env);
      }
      if (e.lit.value || e.lit.negated) fail(e.lit.loc, "Kv effects take a function term f(...)");
      check_function(e.lit.atom, env);
      return;
    case K::kWhen:
      check_formula(e.cond, env, Ctx::kEffectCondition);
      for (const auto& x : e.body) check_effect(x, env);
      return;
    case K::kForall: {
      Env inner = env;
      for (const auto& v : e.vars) {
        if (env.count(v.var)) fail(v.loc, fmt::format("variable '{}' is already bound", v.var));
        inner[v.var] = type(v.type, v.type_loc);
      }
      for (const auto& x : e.body) check_effect(x, inner);
      return;
    }
  }
}

void Compiler::no_vars(const ast::Term& t) const {
  if (t.is_var) fail(t.loc, fmt::format("variable '{}' is not allowed here", t.name));
  for (const auto& a : t.args) no_vars(a);
}

void Compiler::check_init(const ast::InitItem& it) const {
  Env none;
  using K = ast::InitItem::Kind;
  for (const auto& l : it.lits) {
    no_vars(l.atom);
    if (l.value) no_vars(*l.value);
  }
  switch (it.kind) {
    case K::kK:
      check_literal(it.lits[0], none);
      break;
    case K::kKw:
      if (it.lits[0].value || it.lits[0].negated) fail(it.lits[0].loc, "Kw takes an atom p(...)");
      check_predicate(it.lits[0].atom, none);
      break;
    case K::kKv:
      no_vars(it.term);
      check_function(it.term, none);
      break;
    case K::kKx:
      for (const auto& l : it.lits) {
        if (l.value) fail(l.loc, "Kx takes literals p(...) or !p(...), not equalities");
        check_predicate(l.atom, none);
      }
      break;
  }
}

Env Compiler::rule_env(const ast::OracleRule& r) const {
  auto e = exts_.find(r.atom.name);
  if (e == exts_.end()) {
    if (preds_.count(r.atom.name))
      fail(r.atom.loc, fmt::format("'{}' is a predicate, not an extern", r.atom.name));
    fail(r.atom.loc, fmt::format("undeclared extern '{}'", r.atom.name));
  }
  const auto& ps = e->second.params;
  if (r.atom.args.size() != ps.size())
    fail(r.atom.loc, fmt::format("extern '{}' takes {} argument{}, given {}", r.atom.name,
                                 ps.size(), ps.size() == 1 ? "" : "s", r.atom.args.size()));
  Env env;
  for (size_t i = 0; i < ps.size(); ++i) {
    const auto& a = r.atom.args[i];
    if (a.is_var) {
      auto [it, fresh] = env.emplace(a.name, ps[i]);
      if (!fresh && it->second != ps[i])
        fail(a.loc, fmt::format("'{}' is used with two types", a.name));
    } else {
      TypeId t = arg_type(a, env);
      if (t != ps[i])
        fail(a.loc, fmt::format("argument {} of '{}' must be of type '{}', but '{}' is of type "
                                "'{}'",
                                i + 1, r.atom.name, type_name(ps[i]), a.name, type_name(t)));
    }
  }
  return env;
}

void Compiler::check_rule(const ast::OracleRule& r) const {
  Env env = rule_env(r);
  if (r.when) check_formula(*r.when, env, Ctx::kOracle);
}

}  // namespace kvp::knowledge::compile_internal
