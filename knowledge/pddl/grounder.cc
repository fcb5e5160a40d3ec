#include "knowledge/pddl/grounder.h"

#include <fmt/core.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "knowledge/pddl/types.h"

namespace kvp::pddl {
namespace {

// ---- compiled (name-resolved) schema representation -------------------------------------

struct STerm {
  bool variable = false;
  int id = 0;  // parameter index or object id
};

struct CAtom {
  int predicate = -1;  // -1: equality
  std::vector<STerm> args;
};

struct CFormula {
  Formula::Kind kind = Formula::Kind::kTrue;
  CAtom atom;
  std::vector<CFormula> children;
};

struct CLiteral {
  CAtom atom;
  bool positive = true;
};

// The literals that share one chain of enclosing `when` conditions.
struct CEffect {
  std::vector<const CFormula*> conditions;
  std::vector<CLiteral> literals;
};

struct Schema {
  int index = 0;
  std::string name;
  std::vector<int> param_types;  // type index per parameter
  CFormula precondition;
  std::vector<std::unique_ptr<CFormula>> condition_store;  // owns the `when` conditions
  std::vector<CEffect> effects;
  std::optional<CAtom> observe;
  std::vector<const CAtom*> join_atoms;  // positive top-level precondition atoms
  std::vector<std::pair<const CAtom*, bool>> top_equalities;
};

struct VecHash {
  std::size_t operator()(const std::vector<int>& v) const noexcept {
    std::size_t h = v.size();
    for (int x : v) h ^= static_cast<std::size_t>(x) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
  }
};

struct AtomInfo {
  std::vector<int> key;  // predicate, args...
  bool init_true = false;
  bool init_false = false;  // explicitly `(not a)` in :init
  bool uncertain = false;   // in unknown/oneof/or, and not fixed by a known literal
  bool possible = false;    // may be true in some reachable state (relaxed)
  int task_id = -1;
};

class Grounder {
 public:
  Grounder(const PddlInput& input, const GroundingOptions& options)
      : in_(input), options_(options), types_(input.domain) {}

  std::expected<GroundTask, Error> run();

 private:
  Error error(std::string message) const {
    return make_error(in_.problem.file, in_.problem.where, std::move(message));
  }

  int object_id(const std::string& name) const { return objects_.at(name); }
  STerm term(const Term& t, const std::unordered_map<std::string, int>& vars) const {
    if (t.is_variable) return STerm{true, vars.at(t.name)};
    return STerm{false, object_id(t.name)};
  }
  CAtom compile_atom(const Atom& a, const std::unordered_map<std::string, int>& vars) const {
    CAtom c;
    c.predicate = a.predicate == "=" ? -1 : predicates_.at(a.predicate);
    for (const Term& t : a.args) c.args.push_back(term(t, vars));
    return c;
  }
  CFormula compile_formula(const Formula& f,
                           const std::unordered_map<std::string, int>& vars) const {
    CFormula c;
    c.kind = f.kind;
    if (f.kind == Formula::Kind::kAtom) c.atom = compile_atom(f.atom, vars);
    for (const Formula& child : f.children) c.children.push_back(compile_formula(child, vars));
    return c;
  }
  void flatten_effect(const Effect& e, const std::unordered_map<std::string, int>& vars, Schema& s,
                      std::vector<const CFormula*>& conditions, int& group);
  void compile_schemas();
  void collect_join_atoms(const CFormula& f, Schema& s);

  int intern_atom(std::vector<int> key) {
    auto [it, fresh] = atom_ids_.emplace(std::move(key), static_cast<int>(atoms_.size()));
    if (fresh) {
      atoms_.push_back(AtomInfo{it->first});
    }
    return it->second;
  }
  std::optional<int> find_atom(const std::vector<int>& key) const {
    auto it = atom_ids_.find(key);
    if (it == atom_ids_.end()) return std::nullopt;
    return it->second;
  }
  std::vector<int> ground_key(const CAtom& a, const std::vector<int>& binding) const {
    std::vector<int> key;
    key.reserve(a.args.size() + 1);
    key.push_back(a.predicate);
    for (const STerm& t : a.args) key.push_back(t.variable ? binding[t.id] : t.id);
    return key;
  }
  bool is_possible(const std::vector<int>& key) const {
    auto id = find_atom(key);
    return id && atoms_[*id].possible;
  }
  // Known true in every state: static, known true initially, not uncertain.
  bool certainly_true(const std::vector<int>& key) const {
    if (fluent_[key[0]]) return false;
    auto id = find_atom(key);
    return id && atoms_[*id].init_true && !atoms_[*id].uncertain;
  }
  bool relaxed(const CFormula& f, const std::vector<int>& binding, bool negated) const;
  void mark_possible(int id) {
    if (atoms_[id].possible) return;
    add_possible(id);
    changed_ = true;
  }
  void add_possible(int id) {
    atoms_[id].possible = true;
    const std::vector<int>& key = atoms_[id].key;
    possible_by_predicate_[key[0]].push_back(id);
    auto& by_position = possible_index_[key[0]];
    if (by_position.size() < key.size() - 1) by_position.resize(key.size() - 1);
    for (std::size_t k = 1; k < key.size(); ++k) {
      auto& bucket = by_position[k - 1];
      if (bucket.size() <= static_cast<std::size_t>(key[k])) bucket.resize(object_names_.size());
      bucket[key[k]].push_back(id);
    }
  }
  // The possible atoms of `a`'s predicate that agree with its one most selective bound
  // argument (or all of them when no argument is bound yet).
  const std::vector<int>& join_bucket(const CAtom& a, int var,
                                      const std::vector<int>& binding) const {
    const std::vector<int>* best = &possible_by_predicate_[a.predicate];
    const auto& by_position = possible_index_[a.predicate];
    for (std::size_t k = 0; k < a.args.size(); ++k) {
      const STerm& t = a.args[k];
      if (t.variable && t.id >= var) continue;
      const int value = t.variable ? binding[t.id] : t.id;
      if (k >= by_position.size() || by_position[k].empty()) return empty_;
      const std::vector<int>& bucket = by_position[k][value];
      if (bucket.size() < best->size()) best = &bucket;
    }
    return *best;
  }

  std::expected<void, Error> enumerate(const Schema& s);
  void extend(const Schema& s, std::size_t depth, std::vector<int>& binding);
  void fire(const Schema& s, const std::vector<int>& binding);

  // final construction
  int task_atom(int id);
  GroundFormula literal(const std::vector<int>& key, bool positive);
  GroundFormula simplify_formula(const CFormula& f, const std::vector<int>& binding, bool negated);
  void build_init();

  const PddlInput& in_;
  GroundingOptions options_;
  TypeHierarchy types_;
  std::unordered_map<std::string, int> objects_;
  std::vector<std::string> object_names_;
  std::vector<std::string> object_types_;
  std::unordered_map<std::string, int> type_ids_;
  std::vector<std::vector<int>> objects_of_type_;   // by type id
  std::vector<std::vector<bool>> object_has_type_;  // [type][object]
  std::unordered_map<std::string, int> predicates_;
  std::vector<std::string> predicate_names_;
  std::vector<bool> fluent_;
  std::vector<Schema> schemas_;
  std::unordered_map<std::vector<int>, int, VecHash> atom_ids_;
  std::vector<AtomInfo> atoms_;
  std::vector<std::vector<int>> possible_by_predicate_;
  // [predicate][argument position][object] -> possible atoms with that object there.
  std::vector<std::vector<std::vector<std::vector<int>>>> possible_index_;
  const std::vector<int> empty_;
  bool changed_ = false;
  std::size_t bindings_this_pass_ = 0;
  bool over_limit_ = false;
  std::unordered_set<std::vector<int>, VecHash> seen_actions_;
  std::vector<std::vector<int>> ground_actions_;  // schema index, then binding
  GroundTask task_;
};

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

bool Grounder::relaxed(const CFormula& f, const std::vector<int>& binding, bool negated) const {
  switch (f.kind) {
    case Formula::Kind::kTrue:
      return !negated;
    case Formula::Kind::kAtom: {
      if (f.atom.predicate < 0) {
        const auto value = [&](const STerm& t) { return t.variable ? binding[t.id] : t.id; };
        const bool equal = value(f.atom.args[0]) == value(f.atom.args[1]);
        return equal != negated;
      }
      const std::vector<int> key = ground_key(f.atom, binding);
      return negated ? !certainly_true(key) : is_possible(key);
    }
    case Formula::Kind::kNot:
      return relaxed(f.children[0], binding, !negated);
    case Formula::Kind::kAnd:
    case Formula::Kind::kOr: {
      // Under negation a conjunction behaves as a disjunction (De Morgan) and vice versa.
      const bool conjunctive = (f.kind == Formula::Kind::kAnd) != negated;
      for (const CFormula& c : f.children) {
        const bool r = relaxed(c, binding, negated);
        if (conjunctive && !r) return false;
        if (!conjunctive && r) return true;
      }
      return conjunctive;
    }
    case Formula::Kind::kImply: {
      // a -> b  ==  (not a) or b
      const bool premise_false = relaxed(f.children[0], binding, !negated);
      const bool conclusion = relaxed(f.children[1], binding, negated);
      return negated ? (premise_false && conclusion) : (premise_false || conclusion);
    }
  }
  return false;
}

void Grounder::fire(const Schema& s, const std::vector<int>& binding) {
  std::vector<int> key;
  key.reserve(binding.size() + 1);
  key.push_back(s.index);
  key.insert(key.end(), binding.begin(), binding.end());
  if (seen_actions_.insert(key).second) ground_actions_.push_back(key);
  for (const CEffect& e : s.effects) {
    bool ok = true;
    for (const CFormula* c : e.conditions) {
      if (!relaxed(*c, binding, false)) {
        ok = false;
        break;
      }
    }
    if (!ok) continue;
    for (const CLiteral& l : e.literals) {
      if (l.positive) mark_possible(intern_atom(ground_key(l.atom, binding)));
    }
  }
}

void Grounder::extend(const Schema& s, std::size_t depth, std::vector<int>& binding) {
  if (over_limit_) return;
  const std::size_t n = s.param_types.size();
  if (depth == n) {
    if (++bindings_this_pass_ > options_.max_bindings_per_pass) {
      over_limit_ = true;
      return;
    }
    ++task_.stats.bindings_tried;
    if (relaxed(s.precondition, binding, false)) fire(s, binding);
    return;
  }
  const int var = static_cast<int>(depth);
  // Candidates for this parameter: from the smallest join atom whose other variables are all
  // bound already, else every object of the parameter's type.
  const CAtom* best = nullptr;
  std::size_t best_size = 0;
  for (const CAtom* a : s.join_atoms) {
    bool mentions = false;
    bool others_bound = true;
    for (const STerm& t : a->args) {
      if (!t.variable) continue;
      if (t.id == var) mentions = true;
      if (t.id > var) others_bound = false;
    }
    if (!mentions || !others_bound) continue;
    const std::size_t size = join_bucket(*a, var, binding).size();
    if (best == nullptr || size < best_size) {
      best = a;
      best_size = size;
    }
  }
  const int type = s.param_types[depth];
  std::vector<int> candidates;
  if (best != nullptr) {
    for (int id : join_bucket(*best, var, binding)) {
      const std::vector<int>& key = atoms_[id].key;
      int value = -1;
      bool match = true;
      for (std::size_t k = 0; k < best->args.size() && match; ++k) {
        const STerm& t = best->args[k];
        const int v = key[k + 1];
        if (!t.variable) {
          match = v == t.id;
        } else if (t.id == var) {
          if (value >= 0 && value != v) match = false;
          value = v;
        } else {
          match = binding[t.id] == v;
        }
      }
      if (match && value >= 0 && object_has_type_[type][value]) candidates.push_back(value);
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  } else {
    candidates = objects_of_type_[type];
  }
  for (int value : candidates) {
    binding[depth] = value;
    // Prune with every join atom and top-level equality that just became fully bound.
    bool ok = true;
    for (const CAtom* a : s.join_atoms) {
      int max_var = -1;
      for (const STerm& t : a->args) {
        if (t.variable) max_var = std::max(max_var, t.id);
      }
      if (max_var != var) continue;
      if (!is_possible(ground_key(*a, binding))) {
        ok = false;
        break;
      }
    }
    for (const auto& [a, positive] : s.top_equalities) {
      if (!ok) break;
      int max_var = -1;
      for (const STerm& t : a->args) {
        if (t.variable) max_var = std::max(max_var, t.id);
      }
      if (max_var != var) continue;
      const auto value_of = [&](const STerm& t) { return t.variable ? binding[t.id] : t.id; };
      if ((value_of(a->args[0]) == value_of(a->args[1])) != positive) ok = false;
    }
    if (ok) extend(s, depth + 1, binding);
  }
}

std::expected<void, Error> Grounder::enumerate(const Schema& s) {
  std::vector<int> binding(s.param_types.size(), -1);
  extend(s, 0, binding);
  if (over_limit_) {
    return std::unexpected(error(
        fmt::format("grounding gave up: more than {} parameter bindings in one pass (action '{}')",
                    options_.max_bindings_per_pass, s.name)));
  }
  return {};
}

int Grounder::task_atom(int id) {
  AtomInfo& a = atoms_[id];
  if (a.task_id >= 0) return a.task_id;
  a.task_id = static_cast<int>(task_.atom_names.size());
  std::string name = "(" + predicate_names_[a.key[0]];
  for (std::size_t k = 1; k < a.key.size(); ++k) name += " " + object_names_[a.key[k]];
  task_.atom_names.push_back(name + ")");
  GroundAtomParts parts{predicate_names_[a.key[0]], {}};
  for (std::size_t k = 1; k < a.key.size(); ++k) parts.args.push_back(object_names_[a.key[k]]);
  task_.atoms.push_back(std::move(parts));
  return a.task_id;
}

GroundFormula Grounder::literal(const std::vector<int>& key, bool positive) {
  GroundFormula f;
  auto id = find_atom(key);
  const bool fixed = !fluent_[key[0]] && !(id && atoms_[*id].uncertain);
  const bool never = fluent_[key[0]] && !(id && atoms_[*id].possible);
  if (fixed || never) {
    const bool value = fixed ? (id && atoms_[*id].init_true) : false;
    f.kind = value == positive ? GroundFormula::Kind::kTrue : GroundFormula::Kind::kFalse;
    return f;
  }
  f.kind = GroundFormula::Kind::kLiteral;
  f.literal = GroundLiteral{task_atom(*id), positive};
  return f;
}

GroundFormula Grounder::simplify_formula(const CFormula& f, const std::vector<int>& binding,
                                         bool negated) {
  using K = GroundFormula::Kind;
  GroundFormula out;
  switch (f.kind) {
    case Formula::Kind::kTrue:
      out.kind = negated ? K::kFalse : K::kTrue;
      return out;
    case Formula::Kind::kAtom:
      if (f.atom.predicate < 0) {
        const auto value = [&](const STerm& t) { return t.variable ? binding[t.id] : t.id; };
        const bool equal = value(f.atom.args[0]) == value(f.atom.args[1]);
        out.kind = equal != negated ? K::kTrue : K::kFalse;
        return out;
      }
      return literal(ground_key(f.atom, binding), !negated);
    case Formula::Kind::kNot:
      return simplify_formula(f.children[0], binding, !negated);
    case Formula::Kind::kImply:
    case Formula::Kind::kAnd:
    case Formula::Kind::kOr: {
      std::vector<GroundFormula> parts;
      bool conjunctive;
      if (f.kind == Formula::Kind::kImply) {
        conjunctive = negated;  // not(a -> b) == a and not b ; (a -> b) == not a or b
        parts.push_back(simplify_formula(f.children[0], binding, !negated));
        parts.push_back(simplify_formula(f.children[1], binding, negated));
      } else {
        conjunctive = (f.kind == Formula::Kind::kAnd) != negated;
        for (const CFormula& c : f.children) parts.push_back(simplify_formula(c, binding, negated));
      }
      const K absorbing = conjunctive ? K::kFalse : K::kTrue;
      const K neutral = conjunctive ? K::kTrue : K::kFalse;
      const K self = conjunctive ? K::kAnd : K::kOr;
      out.kind = self;
      for (GroundFormula& p : parts) {
        if (p.kind == absorbing) {
          GroundFormula a;
          a.kind = absorbing;
          return a;
        }
        if (p.kind == neutral) continue;
        if (p.kind == self) {  // flatten nested and/and, or/or
          for (GroundFormula& g : p.children) out.children.push_back(std::move(g));
        } else {
          out.children.push_back(std::move(p));
        }
      }
      if (out.children.empty()) {
        out.kind = neutral;
      } else if (out.children.size() == 1) {
        GroundFormula single = std::move(out.children[0]);
        return single;
      }
      return out;
    }
  }
  return out;
}

void Grounder::build_init() {
  // Known literals first: they fix an atom even if it is also listed as unknown.
  for (const InitElement& e : in_.problem.init) {
    if (e.kind != InitElement::Kind::kLiteral) continue;
    const Literal& l = e.literals[0];
    CAtom a = compile_atom(l.atom, {});
    AtomInfo& info = atoms_[intern_atom(ground_key(a, {}))];
    (l.positive ? info.init_true : info.init_false) = true;
  }
  for (const InitElement& e : in_.problem.init) {
    if (e.kind == InitElement::Kind::kLiteral) continue;
    for (const Literal& l : e.literals) {
      AtomInfo& info = atoms_[intern_atom(ground_key(compile_atom(l.atom, {}), {}))];
      if (!info.init_true && !info.init_false) info.uncertain = true;
    }
  }
  for (std::size_t id = 0; id < atoms_.size(); ++id) {
    if (atoms_[id].init_true || atoms_[id].uncertain) add_possible(static_cast<int>(id));
  }
}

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

}  // namespace

std::expected<GroundTask, Error> ground(const PddlInput& input, const GroundingOptions& options) {
  return Grounder(input, options).run();
}

}  // namespace kvp::pddl
