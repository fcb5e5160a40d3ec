// Relaxed reachability: relaxed formula evaluation and parameter-binding enumeration by joins.
#include "knowledge/pddl/grounder_internal.h"

#include <fmt/core.h>

#include <algorithm>

namespace kvp::pddl::grounder_detail {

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

}  // namespace kvp::pddl::grounder_detail
