// Compiler: grounding actions and their effects, including run-time variable parameters.
#include "knowledge/compile_internal.h"

#include <map>

namespace kvp::knowledge::compile_internal {

void Compiler::add_effect(GroundAction& ga, const std::vector<Condition>& cond, Effect e) {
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

void Compiler::ground_effects(const std::vector<ast::Effect>& effects, Binding& b,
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
        // `forall(?g) (K(static(?g, ..)) => ...)`: only the instances whose static condition
        // holds produce effects, so the static relation enumerates them.
        std::vector<const ast::Formula*> gens;
        if (e.body.size() == 1 && e.body[0].kind == K::kWhen)
          collect_generators(e.body[0].cond, gens, false);
        enumerate(e.vars, gens, b, 0, false,
                  [&](Binding& inner) { ground_effects(e.body, inner, cond, ga); });
        for (const auto& v : e.vars) b.erase(v.var);
        break;
      }
    }
  }
}

bool Compiler::contradictory(const std::vector<Condition>& cs) {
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

std::vector<GroundAction> Compiler::ground_actions() {
  std::vector<GroundAction> out;
  bool runtime = !rt_objects_.empty();
  compute_possible_values();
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

void Compiler::collect_runtime_sources(const ast::Formula& f,
                                       std::vector<const ast::Formula*>& out) {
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
void Compiler::collect_runtime_effect_vars(const std::vector<ast::Effect>& effects) {
  for (const auto& e : effects) {
    if (e.kind == ast::Effect::Kind::kAdd && e.db == "Kf" && e.lit.value && e.lit.value->is_var)
      runtime_vars_.insert(e.lit.value->name);
    collect_runtime_effect_vars(e.body);
  }
}

// A parameter bound to the run-time variable [t] that a K(f(args) = ?v) with a Kv-capable f
// constrains needs f(args) = t (other values of such a term are never known).
bool Compiler::runtime_binding_ok(const Binding& b,
                                  const std::vector<const ast::Formula*>& sources) {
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

}  // namespace kvp::knowledge::compile_internal
