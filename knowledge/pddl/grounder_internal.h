#pragma once
/// @file
/// Internal to grounding (grounder.h): the compiled schema representation and the Grounder
/// class shared by the grounder*.cc files. Not part of the public interface.
///
/// Where the pieces live:
/// - grounder.cc: Grounder::run() (the driver) and ground();
/// - grounder_schemas.cc: compile_schemas(), flatten_effect(), collect_join_atoms();
/// - grounder_reachability.cc: relaxed(), fire(), extend(), enumerate() (the relaxed fixpoint);
/// - grounder_construction.cc: task_atom(), literal(), simplify_formula(), build_init().

#include <cstddef>
#include <expected>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/types.h"

namespace kvp::pddl::grounder_detail {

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

}  // namespace kvp::pddl::grounder_detail
