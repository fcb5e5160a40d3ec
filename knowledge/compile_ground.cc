// Compiler: grounding formulas (static decisions, binding enumeration) and the oracle rules.
#include "knowledge/compile_internal.h"

#include <fmt/format.h>

namespace kvp::knowledge::compile_internal {

// ---- grounding ----------------------------------------------------------------------

ObjectId Compiler::ground_arg(const ast::Term& t, const Binding& b) const {
  if (t.is_var) return b.at(t.name);
  return *b_.find_object(t.name);
}

std::vector<ObjectId> Compiler::ground_args(const ast::Term& t, const Binding& b) const {
  std::vector<ObjectId> out;
  out.reserve(t.args.size());
  for (const auto& a : t.args) out.push_back(ground_arg(a, b));
  return out;
}

bool Compiler::static_known(const std::string& pred, const std::vector<ObjectId>& args,
                            bool value) {
  auto& m = value ? static_true_ : static_false_;
  auto it = m.find(pred);
  return it != m.end() && it->second.count(args);
}

ObjectId Compiler::static_value(const std::string& f, const std::vector<ObjectId>& args) {
  auto it = static_value_.find(f);
  if (it == static_value_.end()) return kNoObject;
  auto jt = it->second.find(args);
  return jt == it->second.end() ? kNoObject : jt->second;
}

// Adds the ground query to `out`, or decides it statically.
void Compiler::ground_formula(const ast::Formula& f, Binding& b, GroundConj& out) {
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
void Compiler::collect_generators(const ast::Formula& f,
                                  std::vector<const ast::Formula*>& out) const {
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

bool Compiler::bind(const ast::Term& t, ObjectId v, Binding& b, std::vector<std::string>& bound,
                    const std::set<std::string>& open) const {
  if (!t.is_var) return *b_.find_object(t.name) == v;
  auto it = b.find(t.name);
  if (it != b.end()) return it->second == v;
  if (!open.count(t.name)) return false;
  b[t.name] = v;
  bound.push_back(t.name);
  return true;
}

void Compiler::enumerate(const std::vector<ast::Param>& vars,
                         const std::vector<const ast::Formula*>& gens, Binding& b, size_t gi,
                         bool runtime, const std::function<void(Binding&)>& cb) {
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

void Compiler::ground_oracle(const ast::Problem& p, SymbolicRules& out) {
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

}  // namespace kvp::knowledge::compile_internal
