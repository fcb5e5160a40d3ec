#include "knowledge/compile.h"

#include <fmt/format.h>

#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "knowledge/parser.h"

namespace kvp::knowledge {
namespace {

struct CompileError {
  Error error;
};

struct PredInfo {
  std::vector<TypeId> params;
  bool fluent = false;
};
struct FuncInfo {
  std::vector<TypeId> params;
  TypeId value = -1;
  bool fluent = false;
  bool kv_capable = false;
};
struct ExtInfo {
  std::vector<TypeId> params;
};

using Env = std::map<std::string, TypeId>;
using Binding = std::map<std::string, ObjectId>;

struct GroundConj {
  std::vector<Condition> conds;
  std::vector<Implication> imps;
  bool is_false = false;
};

enum class Ctx { kPrecondition, kGoal, kEffectCondition, kOracle, kForallBody };

class Compiler {
 public:
  explicit Compiler(const ast::Domain& d) : d_(d) {}

  void declare_domain() {
    file_ = d_.file;
    for (const auto& [name, loc] : d_.types) {
      if (b_.find_type(name)) fail(loc, fmt::format("type '{}' is declared twice", name));
      b_.add_type(name);
    }
    std::set<std::string> names;
    auto fresh = [&](const std::string& n, ast::Loc loc) {
      if (!names.insert(n).second) fail(loc, fmt::format("'{}' is declared twice", n));
    };
    auto param_types = [&](const std::vector<ast::Param>& ps) {
      std::vector<TypeId> out;
      std::set<std::string> seen;
      for (const auto& p : ps) {
        if (!seen.insert(p.var).second)
          fail(p.loc, fmt::format("parameter '{}' is declared twice", p.var));
        out.push_back(type(p.type, p.type_loc));
      }
      return out;
    };
    for (const auto& p : d_.predicates) {
      fresh(p.name, p.loc);
      preds_[p.name].params = param_types(p.params);
    }
    for (const auto& f : d_.functions) {
      fresh(f.name, f.loc);
      auto& fi = funcs_[f.name];
      fi.params = param_types(f.params);
      fi.value = type(f.value_type, f.value_type_loc);
    }
    for (const auto& e : d_.externs) {
      fresh(e.name, e.loc);
      exts_[e.name].params = param_types(e.params);
    }
    for (const auto& c : d_.constants) add_object(c);
    std::set<std::string> actions;
    for (const auto& a : d_.actions) {
      if (!actions.insert(a.name).second)
        fail(a.loc, fmt::format("action '{}' is declared twice", a.name));
      Env env;
      param_types(a.params);
      for (const auto& p : a.params) env[p.var] = type(p.type, p.type_loc);
      check_formula(a.pre, env, Ctx::kPrecondition);
      for (const auto& e : a.effects) {
        Env env2 = env;
        check_effect(e, env2);
      }
    }
  }

  CompiledProblem compile_problem(const ast::Problem& p) {
    file_ = p.file;
    if (p.domain_name != d_.name)
      fail(p.domain_loc, fmt::format("problem is for domain '{}', but the domain is '{}'",
                                     p.domain_name, d_.name));
    b_.set_name(p.name);
    for (const auto& o : p.objects) add_object(o);
    objects_of_type_.assign(b_.peek().types().size(), {});
    for (ObjectId o = 0; o < static_cast<ObjectId>(b_.peek().objects().size()); ++o)
      objects_of_type_[b_.peek().objects()[o].type].push_back(o);
    // Check init, goal and oracle before using them.
    Env none;
    for (const auto& it : p.init) check_init(it);
    check_formula(p.goal, none, Ctx::kGoal);
    for (const auto& r : p.oracle) check_rule(r);
    mark_fluents(p);
    load_init(p);

    // Pass 1 without run-time variables; pass 2 adds them if some term can be in Kv.
    std::vector<GroundAction> actions = ground_actions();
    std::set<TermId> kv_terms;
    for (const auto& it : p.init)
      if (it.kind == ast::InitItem::Kind::kKv) kv_terms.insert(init_term(it.term));
    for (const auto& a : actions) {
      for (const auto& e : a.effects)
        if (e.kind == EffectKind::kAddKv) kv_terms.insert(e.id);
      for (const auto& ce : a.conditional)
        for (const auto& e : ce.effects)
          if (e.kind == EffectKind::kAddKv) kv_terms.insert(e.id);
    }
    file_ = p.file;
    if (!kv_terms.empty()) {
      rt_objects_.assign(b_.peek().types().size(), {});
      for (TermId t : kv_terms) {
        ObjectId v = b_.runtime_variable(t);
        rt_objects_[b_.peek().objects()[v].type].push_back(v);
      }
      actions = ground_actions();
    }
    CompiledProblem out;
    file_ = p.file;
    grounding_loc_ = p.goal.loc;
    out.ground_actions_before_pruning = static_cast<long>(actions.size());

    GroundConj goal;
    Binding empty;
    ground_formula(p.goal, empty, goal);
    if (goal.is_false) b_.add_goal(Condition::never());
    for (const auto& c : goal.conds) b_.add_goal(c);
    for (auto& i : goal.imps) b_.add_goal_forall(std::move(i));

    prune_unreachable(actions);
    for (auto& a : actions) b_.add_action(std::move(a));

    out.oracle.default_value = p.oracle_default;
    ground_oracle(p, out.oracle);
    out.task = std::move(b_).build();
    return out;
  }

 private:
  [[noreturn]] void fail(ast::Loc loc, std::string msg) const {
    throw CompileError{Error{file_, loc.line, loc.column, std::move(msg)}};
  }

  TypeId type(const std::string& name, ast::Loc loc) const {
    auto t = b_.find_type(name);
    if (!t) fail(loc, fmt::format("unknown type '{}'", name));
    return *t;
  }

  const std::string& type_name(TypeId t) const { return b_.peek().types()[t]; }

  void add_object(const ast::Constant& c) {
    TypeId t = type(c.type, c.type_loc);
    if (b_.find_object(c.name)) fail(c.loc, fmt::format("object '{}' is declared twice", c.name));
    if (preds_.count(c.name) || funcs_.count(c.name) || exts_.count(c.name))
      fail(c.loc, fmt::format("'{}' is already a predicate, function or extern name", c.name));
    b_.add_object(c.name, t);
  }

  // ---- checking -------------------------------------------------------------------------

  TypeId arg_type(const ast::Term& t, const Env& env) const {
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

  void check_args(const ast::Term& app, const std::vector<TypeId>& params, const Env& env,
                  std::string_view what) const {
    if (app.args.size() != params.size())
      fail(app.loc, fmt::format("{} '{}' takes {} argument{}, given {}", what, app.name,
                                params.size(), params.size() == 1 ? "" : "s", app.args.size()));
    for (size_t i = 0; i < params.size(); ++i) {
      TypeId t = arg_type(app.args[i], env);
      if (t != params[i])
        fail(app.args[i].loc,
             fmt::format("argument {} of '{}' must be of type '{}', but '{}' is of type '{}'",
                         i + 1, app.name, type_name(params[i]), app.args[i].name, type_name(t)));
    }
  }

  void check_predicate(const ast::Term& app, const Env& env) const {
    auto p = preds_.find(app.name);
    if (p != preds_.end()) return check_args(app, p->second.params, env, "predicate");
    if (funcs_.count(app.name))
      fail(app.loc, fmt::format("'{}' is a function: write {}(...) = value", app.name, app.name));
    if (exts_.count(app.name))
      fail(app.loc,
           fmt::format("'{}' is an extern: query it with extern({}(...))", app.name, app.name));
    fail(app.loc, fmt::format("unknown predicate '{}'", app.name));
  }

  TypeId check_function(const ast::Term& app, const Env& env) const {
    auto f = funcs_.find(app.name);
    if (f == funcs_.end()) {
      if (preds_.count(app.name))
        fail(app.loc, fmt::format("'{}' is a predicate, not a function", app.name));
      fail(app.loc, fmt::format("unknown function '{}'", app.name));
    }
    check_args(app, f->second.params, env, "function");
    return f->second.value;
  }

  void check_literal(const ast::Literal& l, const Env& env) const {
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

  void check_formula(const ast::Formula& f, const Env& env, Ctx ctx) const {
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

  void check_effect(const ast::Effect& e, Env& env) const {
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

  void no_vars(const ast::Term& t) const {
    if (t.is_var) fail(t.loc, fmt::format("variable '{}' is not allowed here", t.name));
    for (const auto& a : t.args) no_vars(a);
  }

  void check_init(const ast::InitItem& it) const {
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

  Env rule_env(const ast::OracleRule& r) const {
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

  void check_rule(const ast::OracleRule& r) const {
    Env env = rule_env(r);
    if (r.when) check_formula(*r.when, env, Ctx::kOracle);
  }

  // ---- fluents and the static database ---------------------------------------------------

  void mark_effect(const ast::Effect& e) {
    using K = ast::Effect::Kind;
    if (e.kind == K::kAdd || e.kind == K::kDel) {
      if (e.db == "Kv") {
        funcs_[e.lit.atom.name].fluent = true;
        if (e.kind == K::kAdd) funcs_[e.lit.atom.name].kv_capable = true;
      } else if (e.lit.value) {
        funcs_[e.lit.atom.name].fluent = true;
      } else {
        preds_[e.lit.atom.name].fluent = true;
      }
    }
    for (const auto& x : e.body) mark_effect(x);
  }

  void mark_fluents(const ast::Problem& p) {
    for (const auto& a : d_.actions)
      for (const auto& e : a.effects) mark_effect(e);
    for (const auto& it : p.init) {
      if (it.kind == ast::InitItem::Kind::kKw || it.kind == ast::InitItem::Kind::kKx)
        for (const auto& l : it.lits) preds_[l.atom.name].fluent = true;
      if (it.kind == ast::InitItem::Kind::kKv) {
        funcs_[it.term.name].fluent = true;
        funcs_[it.term.name].kv_capable = true;
      }
    }
  }

  std::vector<ObjectId> const_args(const ast::Term& t) const {
    std::vector<ObjectId> out;
    for (const auto& a : t.args) out.push_back(*b_.find_object(a.name));
    return out;
  }

  TermId init_term(const ast::Term& t) {
    return b_.term(t.name, const_args(t), funcs_.at(t.name).value);
  }

  void load_init(const ast::Problem& p) {
    std::map<AtomId, bool> fluent_atoms;
    std::map<TermId, ObjectId> fluent_values;
    using K = ast::InitItem::Kind;
    for (const auto& it : p.init) {
      if (it.kind == K::kK) {
        const ast::Literal& l = it.lits[0];
        auto args = const_args(l.atom);
        if (l.value) {
          ObjectId v = *b_.find_object(l.value->name);
          auto& fi = funcs_.at(l.atom.name);
          ObjectId old = kNoObject;
          if (fi.fluent) {
            TermId t = b_.term(l.atom.name, args, fi.value);
            auto [pos, fresh] = fluent_values.emplace(t, v);
            if (fresh)
              b_.init_value(t, v);
            else
              old = pos->second;
          } else {
            auto [pos, fresh] = static_value_[l.atom.name].emplace(args, v);
            if (!fresh) old = pos->second;
          }
          if (old != kNoObject && old != v)
            fail(l.loc, fmt::format("'{}' is given two values", l.atom.name));
        } else {
          bool value = !l.negated;
          bool conflict = false;
          if (preds_.at(l.atom.name).fluent) {
            AtomId a = b_.atom(l.atom.name, args);
            auto [pos, fresh] = fluent_atoms.emplace(a, value);
            if (fresh)
              b_.init_atom(a, value);
            else
              conflict = pos->second != value;
          } else {
            auto& mine = value ? static_true_[l.atom.name] : static_false_[l.atom.name];
            auto& other = value ? static_false_[l.atom.name] : static_true_[l.atom.name];
            if (other.count(args)) conflict = true;
            mine.insert(args);
          }
          if (conflict)
            fail(l.loc, fmt::format("'{}' is initially known both true and false", l.atom.name));
        }
      } else if (it.kind == K::kKw) {
        b_.init_kw(b_.atom(it.lits[0].atom.name, const_args(it.lits[0].atom)));
      } else if (it.kind == K::kKv) {
        b_.init_kv(init_term(it.term));
      } else {
        KxSet set;
        for (const auto& l : it.lits)
          set.literals.push_back({b_.atom(l.atom.name, const_args(l.atom)), !l.negated});
        b_.add_kx(std::move(set));
      }
    }
  }

  // ---- grounding ----------------------------------------------------------------------

  ObjectId ground_arg(const ast::Term& t, const Binding& b) const {
    if (t.is_var) return b.at(t.name);
    return *b_.find_object(t.name);
  }
  std::vector<ObjectId> ground_args(const ast::Term& t, const Binding& b) const {
    std::vector<ObjectId> out;
    out.reserve(t.args.size());
    for (const auto& a : t.args) out.push_back(ground_arg(a, b));
    return out;
  }

  bool static_known(const std::string& pred, const std::vector<ObjectId>& args, bool value) {
    auto& m = value ? static_true_ : static_false_;
    auto it = m.find(pred);
    return it != m.end() && it->second.count(args);
  }
  ObjectId static_value(const std::string& f, const std::vector<ObjectId>& args) {
    auto it = static_value_.find(f);
    if (it == static_value_.end()) return kNoObject;
    auto jt = it->second.find(args);
    return jt == it->second.end() ? kNoObject : jt->second;
  }

  // Adds the ground query to `out`, or decides it statically.
  void ground_formula(const ast::Formula& f, Binding& b, GroundConj& out) {
    using K = ast::Formula::Kind;
    auto decide = [&](bool v) {
      if (!v) out.is_false = true;
    };
    switch (f.kind) {
      case K::kTrue:
        return;
      case K::kAnd:
        for (const auto& c : f.children) ground_formula(c, b, out);
        return;
      case K::kEq:
        decide(ground_arg(f.term, b) == ground_arg(f.rhs, b));
        return;
      case K::kNeq:
        decide(ground_arg(f.term, b) != ground_arg(f.rhs, b));
        return;
      case K::kExtern:
      case K::kExternStar: {
        ExternAtomId e = b_.extern_atom(f.term.name, ground_args(f.term, b));
        out.conds.push_back(f.kind == K::kExtern ? Condition::ext(e) : Condition::ext_star(e));
        return;
      }
      case K::kKv:
      case K::kNotKv: {
        auto args = ground_args(f.term, b);
        const auto& fi = funcs_.at(f.term.name);
        if (!fi.fluent) {
          bool known = static_value(f.term.name, args) != kNoObject;
          decide(f.kind == K::kKv ? known : !known);
          return;
        }
        TermId t = b_.term(f.term.name, args, fi.value);
        out.conds.push_back(f.kind == K::kKv ? Condition::kv(t) : Condition::not_kv(t));
        return;
      }
      case K::kK:
      case K::kNotK:
      case K::kKw:
      case K::kNotKw: {
        const ast::Literal& l = f.lit;
        auto args = ground_args(l.atom, b);
        if (l.value) {
          ObjectId v = ground_arg(*l.value, b);
          const auto& fi = funcs_.at(l.atom.name);
          if (!fi.fluent) {
            bool eq = static_value(l.atom.name, args) == v && v != kNoObject;
            decide(f.kind == K::kK ? eq : !eq);
            return;
          }
          TermId t = b_.term(l.atom.name, args, fi.value);
          out.conds.push_back(f.kind == K::kK ? Condition::k_eq(t, v) : Condition::not_k_eq(t, v));
          return;
        }
        if (!preds_.at(l.atom.name).fluent) {
          bool kt = static_known(l.atom.name, args, true);
          bool kf = static_known(l.atom.name, args, false);
          switch (f.kind) {
            case K::kK:
              decide(l.negated ? kf : kt);
              break;
            case K::kNotK:
              decide(l.negated ? !kf : !kt);
              break;
            case K::kKw:
              decide(kt || kf);
              break;
            default:
              decide(!kt && !kf);
              break;
          }
          return;
        }
        AtomId a = b_.atom(l.atom.name, args);
        Condition c;
        switch (f.kind) {
          case K::kK:
            c = l.negated ? Condition::k_not(a) : Condition::k(a);
            break;
          case K::kNotK:
            c = l.negated ? Condition::not_k_not(a) : Condition::not_k(a);
            break;
          case K::kKw:
            c = Condition::kw(a);
            break;
          default:
            c = Condition::not_kw(a);
            break;
        }
        out.conds.push_back(c);
        return;
      }
      case K::kForallK: {
        // Only an antecedent may restrict the instances (a lone body must hold for all).
        std::vector<const ast::Formula*> gens;
        if (f.children.size() == 2) collect_generators(f.children[0], gens);
        for (const auto& v : f.vars) b.erase(v.var);
        enumerate(f.vars, gens, b, 0, false, [&](Binding& inner) {
          GroundConj ante, cons;
          if (f.children.size() == 2) {
            ground_formula(f.children[0], inner, ante);
            if (ante.is_false) return;
            ground_formula(f.children[1], inner, cons);
          } else {
            ground_formula(f.children[0], inner, cons);
          }
          if (!cons.is_false && cons.conds.empty()) return;  // consequent always true
          if (ante.conds.empty()) {
            if (cons.is_false)
              out.is_false = true;
            else
              for (const auto& c : cons.conds) out.conds.push_back(c);
            return;
          }
          Implication imp;
          imp.antecedent = std::move(ante.conds);
          if (cons.is_false)
            imp.consequent = {Condition::never()};
          else
            imp.consequent = std::move(cons.conds);
          out.imps.push_back(std::move(imp));
        });
        for (const auto& v : f.vars) b.erase(v.var);
        return;
      }
    }
  }

  // Positive static K(...) conjuncts can enumerate variable bindings from the static database.
  void collect_generators(const ast::Formula& f, std::vector<const ast::Formula*>& out) const {
    using K = ast::Formula::Kind;
    if (f.kind == K::kAnd) {
      for (const auto& c : f.children) collect_generators(c, out);
      return;
    }
    if (f.kind != K::kK) return;
    if (f.lit.value) {
      if (!funcs_.at(f.lit.atom.name).fluent) out.push_back(&f);
    } else if (!preds_.at(f.lit.atom.name).fluent) {
      out.push_back(&f);
    }
  }

  bool bind(const ast::Term& t, ObjectId v, Binding& b, std::vector<std::string>& bound,
            const std::set<std::string>& open) const {
    if (!t.is_var) return *b_.find_object(t.name) == v;
    auto it = b.find(t.name);
    if (it != b.end()) return it->second == v;
    if (!open.count(t.name)) return false;
    b[t.name] = v;
    bound.push_back(t.name);
    return true;
  }

  void enumerate(const std::vector<ast::Param>& vars, const std::vector<const ast::Formula*>& gens,
                 Binding& b, size_t gi, bool runtime, const std::function<void(Binding&)>& cb) {
    std::set<std::string> open;
    for (const auto& v : vars)
      if (!b.count(v.var)) open.insert(v.var);
    if (open.empty()) {
      // Guard against inputs whose grounding explodes: an error, not an endless compile.
      if (++instances_ > kMaxInstances)
        fail(grounding_loc_,
             fmt::format("grounding too large (more than {} instances)", kMaxInstances));
      cb(b);
      return;
    }
    if (gi < gens.size()) {
      const ast::Literal& l = gens[gi]->lit;
      auto try_tuple = [&](const std::vector<ObjectId>& args, ObjectId value) {
        std::vector<std::string> bound;
        bool ok = true;
        for (size_t i = 0; ok && i < args.size(); ++i)
          ok = bind(l.atom.args[i], args[i], b, bound, open);
        if (ok && l.value) ok = bind(*l.value, value, b, bound, open);
        if (ok) enumerate(vars, gens, b, gi + 1, runtime, cb);
        for (const auto& n : bound) b.erase(n);
      };
      if (l.value) {
        auto it = static_value_.find(l.atom.name);
        if (it == static_value_.end()) return;
        for (const auto& [args, v] : it->second) try_tuple(args, v);
      } else {
        auto& m = l.negated ? static_false_ : static_true_;
        auto it = m.find(l.atom.name);
        if (it == m.end()) return;
        for (const auto& args : it->second) try_tuple(args, kNoObject);
      }
      return;
    }
    // No generator left: enumerate the first open variable over its type.
    for (const auto& v : vars) {
      if (b.count(v.var)) continue;
      TypeId t = *b_.find_type(v.type);
      auto each = [&](ObjectId o) {
        b[v.var] = o;
        enumerate(vars, gens, b, gi, runtime, cb);
        b.erase(v.var);
      };
      for (ObjectId o : objects_of_type_[t]) each(o);
      if (runtime && runtime_vars_.count(v.var) && t < static_cast<TypeId>(rt_objects_.size()))
        for (ObjectId o : rt_objects_[t]) each(o);
      return;
    }
  }

  void add_effect(GroundAction& ga, const std::vector<Condition>& cond, Effect e) {
    if (cond.empty()) {
      ga.effects.push_back(e);
      return;
    }
    for (auto& ce : ga.conditional)
      if (ce.condition == cond) {
        ce.effects.push_back(e);
        return;
      }
    ga.conditional.push_back(ConditionalEffect{cond, {e}});
  }

  void ground_effects(const std::vector<ast::Effect>& effects, Binding& b,
                      const std::vector<Condition>& cond, GroundAction& ga) {
    using K = ast::Effect::Kind;
    for (const auto& e : effects) {
      switch (e.kind) {
        case K::kAdd:
        case K::kDel: {
          bool add = e.kind == K::kAdd;
          auto args = ground_args(e.lit.atom, b);
          if (e.db == "Kv") {
            TermId t = b_.term(e.lit.atom.name, args, funcs_.at(e.lit.atom.name).value);
            add_effect(ga, cond, add ? Effect::add_kv(t) : Effect::del_kv(t));
          } else if (e.lit.value) {
            TermId t = b_.term(e.lit.atom.name, args, funcs_.at(e.lit.atom.name).value);
            ObjectId v = ground_arg(*e.lit.value, b);
            add_effect(ga, cond, add ? Effect::set_value(t, v) : Effect::del_value(t, v));
          } else {
            AtomId a = b_.atom(e.lit.atom.name, args);
            if (e.db == "Kw")
              add_effect(ga, cond, add ? Effect::add_kw(a) : Effect::del_kw(a));
            else if (add)
              add_effect(ga, cond, e.lit.negated ? Effect::add_kf_not(a) : Effect::add_kf(a));
            else
              add_effect(ga, cond, e.lit.negated ? Effect::del_kf_not(a) : Effect::del_kf(a));
          }
          break;
        }
        case K::kWhen: {
          GroundConj c;
          ground_formula(e.cond, b, c);
          if (c.is_false) break;
          std::vector<Condition> all = cond;
          all.insert(all.end(), c.conds.begin(), c.conds.end());
          ground_effects(e.body, b, all, ga);
          break;
        }
        case K::kForall: {
          std::vector<const ast::Formula*> none;
          enumerate(e.vars, none, b, 0, false,
                    [&](Binding& inner) { ground_effects(e.body, inner, cond, ga); });
          for (const auto& v : e.vars) b.erase(v.var);
          break;
        }
      }
    }
  }

  static bool contradictory(const std::vector<Condition>& cs) {
    std::map<std::pair<int, int32_t>, std::vector<const Condition*>> by;
    for (const auto& c : cs) {
      if (c.kind == CondKind::kFalse) return true;
      if (c.is_atom_query())
        by[{0, c.id}].push_back(&c);
      else if (c.is_term_query())
        by[{1, c.id}].push_back(&c);
    }
    for (const auto& [k, list] : by)
      for (const Condition* a : list)
        for (const Condition* b : list) {
          if (a->negation() && *a->negation() == *b) return true;
          if (a->kind == CondKind::kK && b->kind == CondKind::kKNot) return true;
          if (a->kind == CondKind::kKEq && b->kind == CondKind::kKEq && a->value != b->value)
            return true;
        }
    return false;
  }

  std::vector<GroundAction> ground_actions() {
    std::vector<GroundAction> out;
    bool runtime = !rt_objects_.empty();
    for (const auto& a : d_.actions) {
      file_ = d_.file;
      grounding_loc_ = a.loc;
      std::vector<const ast::Formula*> gens;
      collect_generators(a.pre, gens);
      // Parameters that may take a run-time variable: ?v in a top-level K(f(...) = ?v).
      runtime_vars_.clear();
      std::vector<const ast::Formula*> rt_sources;
      if (runtime) {
        collect_runtime_sources(a.pre, rt_sources);
        collect_runtime_effect_vars(a.effects);
      }
      Binding b;
      enumerate(a.params, gens, b, 0, runtime, [&](Binding& full) {
        if (runtime && !runtime_binding_ok(full, rt_sources)) return;
        GroundConj pre;
        ground_formula(a.pre, full, pre);
        if (pre.is_false || contradictory(pre.conds)) return;
        GroundAction ga;
        ga.name = a.name;
        for (const auto& p : a.params) ga.args.push_back(full.at(p.var));
        ga.pre = std::move(pre.conds);
        ga.foralls = std::move(pre.imps);
        ground_effects(a.effects, full, {}, ga);
        out.push_back(std::move(ga));
      });
    }
    return out;
  }

  void collect_runtime_sources(const ast::Formula& f, std::vector<const ast::Formula*>& out) {
    using K = ast::Formula::Kind;
    if (f.kind == K::kAnd) {
      for (const auto& c : f.children) collect_runtime_sources(c, out);
      return;
    }
    if (f.kind == K::kK && f.lit.value && f.lit.value->is_var) {
      runtime_vars_.insert(f.lit.value->name);
      if (funcs_.at(f.lit.atom.name).kv_capable) out.push_back(&f);
    }
  }

  // Parameters assigned as a function value by an effect (add(Kf, f = ?v)) may also take a
  // run-time variable: moving to "wherever the object turns out to be".
  void collect_runtime_effect_vars(const std::vector<ast::Effect>& effects) {
    for (const auto& e : effects) {
      if (e.kind == ast::Effect::Kind::kAdd && e.db == "Kf" && e.lit.value && e.lit.value->is_var)
        runtime_vars_.insert(e.lit.value->name);
      collect_runtime_effect_vars(e.body);
    }
  }

  // A parameter bound to the run-time variable [t] that a K(f(args) = ?v) with a Kv-capable f
  // constrains needs f(args) = t (other values of such a term are never known).
  bool runtime_binding_ok(const Binding& b, const std::vector<const ast::Formula*>& sources) {
    const auto& objs = b_.peek().objects();
    for (const auto& [var, o] : b) {
      if (!objs[o].runtime_of) continue;
      bool constrained = false, ok = false;
      for (const ast::Formula* f : sources) {
        if (f->lit.value->name != var) continue;
        constrained = true;
        auto t = b_.find_term(f->lit.atom.name, ground_args(f->lit.atom, b));
        if (t && *t == *objs[o].runtime_of) ok = true;
      }
      if (constrained && !ok) return false;
    }
    return true;
  }

  // Optimistic reachability (negative queries, externs and forallK ignored; Kw gives both
  // truth values). Actions never applicable under it are dropped.
  void prune_unreachable(std::vector<GroundAction>& actions) {
    const Task& t = b_.peek();
    size_t na = t.atoms().size(), nt = t.terms().size();
    std::vector<char> at(na), af(na), aw(na), kv(nt), anyv(nt);
    std::set<std::pair<TermId, ObjectId>> vals;
    const auto& init = t.initial();
    for (auto [a, v] : init.kf_atoms) (v ? at : af)[a] = 1;
    for (auto [term, v] : init.kf_values) {
      vals.insert({term, v});
      anyv[term] = 1;
    }
    for (AtomId a : init.kw) at[a] = af[a] = 1;
    for (TermId term : init.kv) kv[term] = 1;
    for (const auto& s : t.kx_sets())
      for (auto [a, pos] : s.literals) {
        (void)pos;
        at[a] = af[a] = 1;
      }
    auto ok = [&](const Condition& c) {
      switch (c.kind) {
        case CondKind::kK:
          return at[c.id] != 0;
        case CondKind::kKNot:
          return af[c.id] != 0;
        case CondKind::kKw:
          return at[c.id] || af[c.id] || aw[c.id];
        case CondKind::kKEq: {
          const auto& rt = t.objects()[c.value].runtime_of;
          if (rt && *rt == c.id) return kv[c.id] || anyv[c.id];
          return vals.count({c.id, c.value}) != 0;
        }
        case CondKind::kKv:
          return kv[c.id] || anyv[c.id];
        case CondKind::kFalse:
          return false;
        default:
          return true;
      }
    };
    auto all_ok = [&](const std::vector<Condition>& cs) {
      for (const auto& c : cs)
        if (!ok(c)) return false;
      return true;
    };
    auto fire = [&](const Effect& e) {
      bool changed = false;
      auto set = [&](char& x) {
        if (!x) {
          x = 1;
          changed = true;
        }
      };
      switch (e.kind) {
        case EffectKind::kAddKf:
          set(at[e.id]);
          break;
        case EffectKind::kAddKfNot:
          set(af[e.id]);
          break;
        case EffectKind::kAddKw:
          set(aw[e.id]);
          set(at[e.id]);
          set(af[e.id]);
          break;
        case EffectKind::kSetValue:
          if (vals.insert({e.id, e.value}).second) changed = true;
          set(anyv[e.id]);
          break;
        case EffectKind::kAddKv:
          set(kv[e.id]);
          break;
        default:
          break;
      }
      return changed;
    };
    std::vector<char> reached(actions.size());
    bool changed = true;
    while (changed) {
      changed = false;
      for (size_t i = 0; i < actions.size(); ++i) {
        const auto& a = actions[i];
        if (!reached[i]) {
          if (!all_ok(a.pre)) continue;
          reached[i] = 1;
          changed = true;
          for (const auto& e : a.effects) changed |= fire(e);
        }
        for (const auto& ce : a.conditional)
          if (all_ok(ce.condition))
            for (const auto& e : ce.effects) changed |= fire(e);
      }
    }
    std::vector<GroundAction> kept;
    for (size_t i = 0; i < actions.size(); ++i) {
      if (!reached[i]) continue;
      auto& a = actions[i];
      std::erase_if(a.foralls, [&](const Implication& imp) { return !all_ok(imp.antecedent); });
      std::erase_if(a.conditional,
                    [&](const ConditionalEffect& ce) { return !all_ok(ce.condition); });
      kept.push_back(std::move(a));
    }
    actions = std::move(kept);
  }

  void ground_oracle(const ast::Problem& p, SymbolicRules& out) {
    const Task& t = b_.peek();
    size_t n = t.extern_atoms().size();
    out.by_extern.assign(n, {});
    for (const auto& r : p.oracle) {
      for (ExternAtomId e = 0; e < static_cast<ExternAtomId>(n); ++e) {
        const auto& ea = t.extern_atoms()[e];
        if (ea.name != r.atom.name) continue;
        Binding b;
        bool match = true;
        for (size_t i = 0; match && i < ea.args.size(); ++i) {
          const auto& a = r.atom.args[i];
          if (a.is_var) {
            auto [it, fresh] = b.emplace(a.name, ea.args[i]);
            match = fresh || it->second == ea.args[i];
          } else {
            match = *b_.find_object(a.name) == ea.args[i];
          }
        }
        if (!match) continue;
        GroundConj when;
        if (r.when) ground_formula(*r.when, b, when);
        if (when.is_false) continue;
        out.by_extern[e].push_back(SymbolicRule{std::move(when.conds), r.value, r.payload});
      }
    }
  }

  static constexpr long kMaxInstances = 1'000'000;
  const ast::Domain& d_;
  std::string file_;
  ast::Loc grounding_loc_;
  long instances_ = 0;
  TaskBuilder b_;
  std::unordered_map<std::string, PredInfo> preds_;
  std::unordered_map<std::string, FuncInfo> funcs_;
  std::unordered_map<std::string, ExtInfo> exts_;
  std::vector<std::vector<ObjectId>> objects_of_type_;
  std::vector<std::vector<ObjectId>> rt_objects_;
  std::set<std::string> runtime_vars_;
  std::unordered_map<std::string, std::set<std::vector<ObjectId>>> static_true_, static_false_;
  std::unordered_map<std::string, std::map<std::vector<ObjectId>, ObjectId>> static_value_;
};

}  // namespace

std::expected<void, Error> check_domain(const ast::Domain& domain) {
  try {
    Compiler c(domain);
    c.declare_domain();
    return {};
  } catch (const CompileError& e) {
    return std::unexpected(e.error);
  }
}

std::expected<CompiledProblem, Error> compile(const ast::Domain& domain,
                                              const ast::Problem& problem) {
  try {
    Compiler c(domain);
    c.declare_domain();
    return c.compile_problem(problem);
  } catch (const CompileError& e) {
    return std::unexpected(e.error);
  }
}

std::expected<CompiledProblem, Error> compile_files(const std::string& domain_path,
                                                    const std::string& problem_path) {
  auto dt = read_text_file(domain_path);
  if (!dt) return std::unexpected(dt.error());
  auto pt = read_text_file(problem_path);
  if (!pt) return std::unexpected(pt.error());
  auto d = parse_domain(*dt, domain_path);
  if (!d) return std::unexpected(d.error());
  auto p = parse_problem(*pt, problem_path);
  if (!p) return std::unexpected(p.error());
  return compile(*d, *p);
}

}  // namespace kvp::knowledge
