// Compiling action schemas: name resolution, flattened effects, join atoms.
#include "knowledge/pddl/grounder_internal.h"

#include <memory>

namespace kvp::pddl::grounder_detail {

void Grounder::flatten_effect(const Effect& e, const std::unordered_map<std::string, int>& vars,
                              Schema& s, std::vector<const CFormula*>& conditions, int& group) {
  switch (e.kind) {
    case Effect::Kind::kLiteral:
      if (group < 0) {
        group = static_cast<int>(s.effects.size());
        s.effects.push_back(CEffect{conditions, {}});
      }
      s.effects[group].literals.push_back(
          CLiteral{compile_atom(e.literal.atom, vars), e.literal.positive});
      return;
    case Effect::Kind::kAnd:
      for (const Effect& c : e.children) flatten_effect(c, vars, s, conditions, group);
      return;
    case Effect::Kind::kWhen: {
      s.condition_store.push_back(std::make_unique<CFormula>(compile_formula(e.condition, vars)));
      conditions.push_back(s.condition_store.back().get());
      int inner = -1;
      for (const Effect& c : e.children) flatten_effect(c, vars, s, conditions, inner);
      conditions.pop_back();
      return;
    }
  }
}

void Grounder::collect_join_atoms(const CFormula& f, Schema& s) {
  if (f.kind == Formula::Kind::kAnd) {
    for (const CFormula& c : f.children) collect_join_atoms(c, s);
  } else if (f.kind == Formula::Kind::kAtom) {
    if (f.atom.predicate < 0) {
      s.top_equalities.emplace_back(&f.atom, true);
    } else {
      s.join_atoms.push_back(&f.atom);
    }
  } else if (f.kind == Formula::Kind::kNot && f.children[0].kind == Formula::Kind::kAtom &&
             f.children[0].atom.predicate < 0) {
    s.top_equalities.emplace_back(&f.children[0].atom, false);
  }
}

void Grounder::compile_schemas() {
  const Domain& d = in_.domain;
  schemas_.resize(d.actions.size());
  for (std::size_t i = 0; i < d.actions.size(); ++i) {
    const Action& a = d.actions[i];
    Schema& s = schemas_[i];
    s.index = static_cast<int>(i);
    s.name = a.name;
    std::unordered_map<std::string, int> vars;
    for (std::size_t k = 0; k < a.params.size(); ++k) {
      vars[a.params[k].name] = static_cast<int>(k);
      s.param_types.push_back(type_ids_.at(a.params[k].type));
    }
    if (a.precondition) s.precondition = compile_formula(*a.precondition, vars);
    if (a.effect) {
      std::vector<const CFormula*> conditions;
      int group = -1;
      flatten_effect(*a.effect, vars, s, conditions, group);
    }
    if (a.observe) s.observe = compile_atom(*a.observe, vars);
    collect_join_atoms(s.precondition, s);
  }
}

}  // namespace kvp::pddl::grounder_detail
