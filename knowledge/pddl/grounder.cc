// Grounding entry point: ground() and the driver Grounder::run().
#include "knowledge/pddl/grounder.h"

#include <algorithm>

#include "knowledge/pddl/grounder_internal.h"

namespace kvp::pddl {
namespace grounder_detail {

std::expected<GroundTask, Error> Grounder::run() {
  const Domain& d = in_.domain;
  const Problem& p = in_.problem;
  task_.domain_name = d.name;
  task_.problem_name = p.name;
  task_.domain_file = d.file;
  task_.problem_file = p.file;
  // Objects: domain constants, then problem objects (a repeated name keeps its first entry).
  for (const auto* list : {&d.constants, &p.objects}) {
    for (const TypedName& o : *list) {
      if (objects_.emplace(o.name, static_cast<int>(object_names_.size())).second) {
        object_names_.push_back(o.name);
        object_types_.push_back(o.type);
      }
    }
  }
  for (std::size_t o = 0; o < object_names_.size(); ++o) {
    task_.objects.push_back(GroundObject{object_names_[o], object_types_[o]});
  }
  // Types: every type named anywhere (declared or implicit), each with its objects.
  auto add_type = [&](const std::string& t) {
    if (type_ids_.emplace(t, static_cast<int>(type_ids_.size())).second) {
      std::vector<bool> has(object_names_.size(), false);
      std::vector<int> members;
      for (std::size_t o = 0; o < object_names_.size(); ++o) {
        if (types_.is_subtype(object_types_[o], t)) {
          has[o] = true;
          members.push_back(static_cast<int>(o));
        }
      }
      object_has_type_.push_back(std::move(has));
      objects_of_type_.push_back(std::move(members));
    }
  };
  add_type("object");
  for (const Action& a : d.actions) {
    for (const TypedName& t : a.params) add_type(t.type);
  }
  for (const PredicateDecl& pd : d.predicates) {
    predicates_.emplace(pd.name, static_cast<int>(predicate_names_.size()));
    predicate_names_.push_back(pd.name);
  }
  fluent_.assign(predicate_names_.size(), false);
  possible_by_predicate_.resize(predicate_names_.size());
  possible_index_.resize(predicate_names_.size());
  compile_schemas();
  for (const Schema& s : schemas_) {
    for (const CEffect& e : s.effects) {
      for (const CLiteral& l : e.literals) fluent_[l.atom.predicate] = true;
    }
  }
  task_.stats.schemas = schemas_.size();
  task_.stats.static_predicates =
      static_cast<std::size_t>(std::count(fluent_.begin(), fluent_.end(), false));
  build_init();

  // Relaxed reachability to a fixpoint.
  do {
    changed_ = false;
    bindings_this_pass_ = 0;
    ++task_.stats.reachability_passes;
    for (const Schema& s : schemas_) {
      if (auto r = enumerate(s); !r) return std::unexpected(r.error());
    }
  } while (changed_);

  // Uncertain atoms and constraint atoms are part of the task even if no action mentions them:
  // the constraints couple them to atoms that actions do observe.
  for (std::size_t id = 0; id < atoms_.size(); ++id) {
    if (atoms_[id].uncertain) task_atom(static_cast<int>(id));
  }
  for (const InitElement& e : p.init) {
    if (e.kind != InitElement::Kind::kOneOf && e.kind != InitElement::Kind::kOr) continue;
    std::vector<GroundLiteral> lits;
    for (const Literal& l : e.literals) {
      const int id = *find_atom(ground_key(compile_atom(l.atom, {}), {}));
      lits.push_back(GroundLiteral{task_atom(id), l.positive});
    }
    const bool oneof = e.kind == InitElement::Kind::kOneOf;
    (oneof ? task_.oneof : task_.clauses).push_back(std::move(lits));
    (oneof ? task_.oneof_where : task_.clause_where).push_back(e.where);
  }

  std::sort(ground_actions_.begin(), ground_actions_.end());
  for (const std::vector<int>& ga : ground_actions_) {
    const Schema& s = schemas_[ga[0]];
    const std::vector<int> binding(ga.begin() + 1, ga.end());
    GroundAction action;
    action.name = s.name;
    action.schema = s.index;
    action.where = d.actions[static_cast<std::size_t>(s.index)].where;
    for (int o : binding) action.args.push_back(object_names_[o]);
    action.precondition = simplify_formula(s.precondition, binding, false);
    if (action.precondition.kind == GroundFormula::Kind::kFalse) continue;
    for (const CEffect& e : s.effects) {
      CFormula conjunction;
      conjunction.kind = Formula::Kind::kAnd;
      for (const CFormula* c : e.conditions) conjunction.children.push_back(*c);
      GroundEffect ge;
      ge.condition = simplify_formula(conjunction, binding, false);
      if (ge.condition.kind == GroundFormula::Kind::kFalse) continue;
      for (const CLiteral& l : e.literals) {
        const std::vector<int> key = ground_key(l.atom, binding);
        auto id = find_atom(key);
        if (l.positive) {
          ge.add.push_back(task_atom(intern_atom(key)));
        } else if (id && atoms_[*id].possible) {
          ge.del.push_back(task_atom(*id));
        }
      }
      if (!ge.add.empty() || !ge.del.empty()) action.effects.push_back(std::move(ge));
    }
    if (s.observe) action.observe = task_atom(intern_atom(ground_key(*s.observe, binding)));
    task_.actions.push_back(std::move(action));
  }
  CFormula goal;
  {
    std::unordered_map<std::string, int> none;
    goal = compile_formula(p.goal, none);
  }
  task_.goal = simplify_formula(goal, {}, false);
  task_.goal_where = p.goal.where;
  for (const AtomInfo& a : atoms_) {
    if (a.task_id < 0) continue;
    if (a.init_true) task_.init_true.push_back(a.task_id);
    if (a.uncertain) task_.unknown.push_back(a.task_id);
  }
  std::sort(task_.init_true.begin(), task_.init_true.end());
  std::sort(task_.unknown.begin(), task_.unknown.end());
  task_.build_indices();
  return std::move(task_);
}

}  // namespace grounder_detail

std::expected<GroundTask, Error> ground(const PddlInput& input, const GroundingOptions& options) {
  return grounder_detail::Grounder(input, options).run();
}

}  // namespace kvp::pddl
