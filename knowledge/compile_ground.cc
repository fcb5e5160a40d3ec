// Compiler: grounding formulas (static decisions, binding enumeration) and the oracle rules.
#include "knowledge/compile_internal.h"

#include <fmt/format.h>

#include <algorithm>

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

// Positive static K(...) conjuncts (and possible fluent values) enumerate variable bindings.
void Compiler::collect_generators(const ast::Formula& f, std::vector<const ast::Formula*>& out,
                                  bool fluent_ok) const {
  size_t first = out.size();
  collect_generators_rec(f, out, fluent_ok);
  // Static relations first: they usually bind the most selective variables.
  std::stable_partition(out.begin() + static_cast<long>(first), out.end(),
                        [&](const ast::Formula* g) {
                          return g->lit.value ? !funcs_.at(g->lit.atom.name).fluent
                                              : !preds_.at(g->lit.atom.name).fluent;
                        });
}

void Compiler::collect_generators_rec(const ast::Formula& f, std::vector<const ast::Formula*>& out,
                                      bool fluent_ok) const {
  using K = ast::Formula::Kind;
  if (f.kind == K::kAnd) {
    for (const auto& c : f.children) collect_generators_rec(c, out, fluent_ok);
    return;
  }
  if (f.kind != K::kK) return;
  if (f.lit.value) {
    const auto& fi = funcs_.at(f.lit.atom.name);
    if (!fi.fluent || (fluent_ok && use_possible_ && possible_value_.count(f.lit.atom.name)))
      out.push_back(&f);
  } else if (!preds_.at(f.lit.atom.name).fluent) {
    out.push_back(&f);
  }
}

const std::vector<std::vector<ObjectId>>* Compiler::generator_tuples(
    const ast::Literal& l, uint32_t mask, const std::vector<ObjectId>& key) {
  std::string name;
  bool fluent_fn = l.value && funcs_.at(l.atom.name).fluent;
  if (l.value)
    name = (fluent_fn ? "P:" : "V:") + l.atom.name;
  else
    name = (l.negated ? "F:" : "T:") + l.atom.name;
  auto [it, fresh] = relations_.try_emplace(name);
  Relation& r = it->second;
  if (fresh) {
    if (fluent_fn) {
      auto pv = possible_value_.find(l.atom.name);
      if (pv != possible_value_.end()) r.tuples.assign(pv->second.begin(), pv->second.end());
    } else if (l.value) {
      auto sv = static_value_.find(l.atom.name);
      if (sv != static_value_.end())
        for (const auto& [args, v] : sv->second) {
          r.tuples.push_back(args);
          r.tuples.back().push_back(v);
        }
    } else {
      auto& m = l.negated ? static_false_ : static_true_;
      auto st = m.find(l.atom.name);
      if (st != m.end()) r.tuples.assign(st->second.begin(), st->second.end());
    }
  }
  if (mask == 0) return &r.tuples;
  if (r.indexed.insert(mask).second)
    for (const auto& t : r.tuples) {
      std::vector<ObjectId> k;
      for (size_t i = 0; i < t.size(); ++i)
        if (mask & (1u << i)) k.push_back(t[i]);
      r.index[{mask, std::move(k)}].push_back(t);
    }
  auto jt = r.index.find({mask, key});
  static const std::vector<std::vector<ObjectId>> kNone;
  return jt == r.index.end() ? &kNone : &jt->second;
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
    // Positions already determined (constants, bound variables) select the tuples through an
    // index: the product is never formed over tuples that cannot match.
    std::vector<const ast::Term*> pos;
    for (const auto& a : l.atom.args) pos.push_back(&a);
    if (l.value) pos.push_back(&*l.value);
    uint32_t mask = 0;
    std::vector<ObjectId> key;
    for (size_t i = 0; i < pos.size() && i < 32; ++i) {
      const ast::Term& t = *pos[i];
      if (!t.is_var) {
        mask |= 1u << i;
        key.push_back(*b_.find_object(t.name));
      } else if (auto it = b.find(t.name); it != b.end()) {
        mask |= 1u << i;
        key.push_back(it->second);
      }
    }
    const auto* tuples = generator_tuples(l, mask, key);
    for (const auto& tup : *tuples) {
      std::vector<std::string> bound;
      bool ok = tup.size() == pos.size();
      for (size_t i = 0; ok && i < pos.size(); ++i) ok = bind(*pos[i], tup[i], b, bound, open);
      if (ok) enumerate(vars, gens, b, gi + 1, runtime, cb);
      for (const auto& n : bound) b.erase(n);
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

namespace {
bool sets_value(const std::vector<ast::Effect>& effects) {
  for (const auto& e : effects)
    if ((e.kind == ast::Effect::Kind::kAdd && e.db == "Kf" && e.lit.value) || sets_value(e.body))
      return true;
  return false;
}
}  // namespace

void Compiler::compute_possible_values() {
  possible_value_.clear();
  relations_.clear();
  use_possible_ = false;
  // Run-time variables can be values (K(t = [t]) through Kv): no approximation then.
  if (!rt_objects_.empty()) return;
  for (const auto& [name, fi] : funcs_)
    if (fi.fluent && !fi.kv_capable) possible_value_[name];
  const Task& t = b_.peek();
  for (auto [term, v] : t.initial().kf_values) {
    const GroundTerm& gt = t.terms()[term];
    auto it = possible_value_.find(gt.function);
    if (it == possible_value_.end()) continue;
    auto tup = gt.args;
    tup.push_back(v);
    it->second.insert(std::move(tup));
  }
  for (const auto& a : d_.actions) {
    if (!sets_value(a.effects)) continue;
    grounding_loc_ = a.loc;
    std::vector<const ast::Formula*> gens;
    collect_generators(a.pre, gens, false);
    Binding b;
    // Only the static generators filter (a superset; nothing is interned here).
    enumerate(a.params, gens, b, 0, false,
              [&](Binding& full) { collect_set_values(a.effects, full); });
  }
  relations_.clear();
  use_possible_ = true;
}

void Compiler::collect_set_values(const std::vector<ast::Effect>& effects, Binding& b) {
  using K = ast::Effect::Kind;
  for (const auto& e : effects) {
    if (e.kind == K::kAdd && e.db == "Kf" && e.lit.value) {
      auto it = possible_value_.find(e.lit.atom.name);
      if (it == possible_value_.end()) continue;
      auto tup = ground_args(e.lit.atom, b);
      tup.push_back(ground_arg(*e.lit.value, b));
      it->second.insert(std::move(tup));
    } else if (e.kind == K::kWhen) {
      collect_set_values(e.body, b);
    } else if (e.kind == K::kForall && sets_value(e.body)) {
      std::vector<const ast::Formula*> gens;
      if (e.body.size() == 1 && e.body[0].kind == K::kWhen)
        collect_generators(e.body[0].cond, gens, false);
      enumerate(e.vars, gens, b, 0, false,
                [&](Binding& inner) { collect_set_values(e.body, inner); });
      for (const auto& v : e.vars) b.erase(v.var);
    }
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
