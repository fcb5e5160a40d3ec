// plan() and to_string(PlanStatus); the Planner's driver, setup, Kx components and limits.
#include "knowledge/planner.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>

#include "knowledge/explain.h"
#include "knowledge/goal_agenda.h"
#include "knowledge/planner_internal.h"
#include "knowledge/relaxation.h"
#include "knowledge/role_ranks.h"
#include "knowledge/semantics.h"

namespace kvp::knowledge {

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kUnsolvable:
      return "unsolvable";
    case PlanStatus::kLimitReached:
      return "limit_reached";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "?";
}

namespace planner_internal {

PlanResult Planner::run() {
  PlanResult result;
  std::optional<KnowledgeState> init = opt_.start != nullptr
                                           ? std::optional<KnowledgeState>(*opt_.start)
                                           : consistent_initial_state();
  if (!init) {
    result.status = PlanStatus::kInvalidInput;
    result.reason = "the initial knowledge contradicts a Kx (exclusive-or) set";
    return result;
  }
  setup(*init);
  // Known contradictory (an :init the translation already rejects) only through an
  // approximation; the ex-falso rule has then declared the goal, as a step of it would. The
  // reuse argument (planner_reuse.cc) takes every state to be a closed, possible one.
  if (!close(*init)) reuse_ok_ = false;
  settle_atoms(*init);
  // A goal query that no state can satisfy (e.g. decided false while grounding, or a value
  // no effect produces) needs no search.
  for (size_t g = 0; g < task_.goal().size(); ++g)
    if (relaxed_.goal_facts()[g] == RelaxedTask::kImpossible &&
        !holds(task_, task_.goal()[g], *init, &cache_)) {
      result.status = PlanStatus::kUnsolvable;
      result.explanation = explain_failure(relaxed_, *init, cache_);
      result.explanation.search_complete = true;  // proven without search
      result.reason = "goal " + task_.condition_name(task_.goal()[g]) +
                      " can never hold (no effect or initial knowledge gives it; no search " +
                      "needed); " + result.explanation.to_string();
      return result;
    }
  goal_node_ = add_node(PlanNode{}, goal_w());
  std::optional<int> root = solve(*init, 0, 0);
  result.stats = stats_;
  result.stats.search_time_s = std::chrono::duration<double>(Clock::now() - start_time_).count();
  result.stats.evaluated = ff_.evaluations();
  result.stats.extern_calls = cache_.misses();
  result.stats.extern_cache_hits = cache_.hits();
  result.stats.goal_tiers = static_cast<int>(tiers_.size());
  if (root) {
    tree_.set_root(*root);
    compact();
    TreeSize ts = tree_.tree_size();
    result.stats.plan_steps = ts.stored_steps;
    result.stats.branch_points = ts.stored_branches;
    result.stats.tree_steps = ts.steps;
    result.stats.tree_leaves = ts.leaves;
    result.status = PlanStatus::kSolved;
    result.plan = std::move(tree_);
  } else if (limit_hit_) {
    result.status = PlanStatus::kLimitReached;
    result.reason = limit_reason_ + " (search incomplete)";
  } else {
    result.status = PlanStatus::kUnsolvable;
    result.reason = "search space exhausted (complete search): no contingent plan exists";
  }
  if (!root) {
    // Say why, as far as the relaxation can tell: unreachable goals, the missing knowledge,
    // the extern checks that block their achievers.
    result.explanation = explain_failure(relaxed_, *init, cache_);
    result.explanation.search_complete = result.status == PlanStatus::kUnsolvable;
    // After a limit, "the actions interfere" would claim more than is known: say only what
    // the relaxation proves.
    const auto& e = result.explanation;
    if (e.search_complete || !e.unreachable_goals.empty() || !e.blocked_goals.empty())
      result.reason += "; " + e.to_string();
  }
  return result;
}

std::optional<KnowledgeState> Planner::consistent_initial_state() {
  KnowledgeState s = task_.initial_state();
  // initial_state() retires contradictory sets; check them on the raw databases.
  KnowledgeState raw(task_.num_atoms(), task_.num_terms(),
                     static_cast<int>(task_.kx_sets().size()));
  for (auto [a, v] : task_.initial().kf_atoms) raw.set_kf(a, v ? Truth::kTrue : Truth::kFalse);
  for (int i = 0; i < static_cast<int>(task_.kx_sets().size()); ++i) raw.set_kx_active(i, true);
  if (!apply_kx_inference(task_, raw)) return std::nullopt;
  return s;
}

void Planner::setup(const KnowledgeState& init) {
  if (opt_.goal_agenda) {
    tiers_ = goal_agenda(relaxed_, init, opt_.latest_goal_tiers);
  } else {
    std::vector<int> all;
    for (int i = 0; i < static_cast<int>(task_.goal().size()); ++i) all.push_back(i);
    tiers_ = {all};
  }
  lasting_goals_one_by_one();
  std::vector<int> facts;
  Conds conds;
  for (const auto& tier : tiers_) {
    for (int g : tier) {
      conds.push_back(task_.goal()[g]);
      facts.push_back(relaxed_.goal_facts()[g]);
    }
    tier_conds_.push_back(conds);
    tier_facts_.push_back(facts);
  }
  for (int f : relaxed_.goal_forall_facts()) tier_facts_.back().push_back(f);
  // Branching is only useful on atoms some query needs known one way or the other.
  relevant_.assign(task_.num_atoms(), 0);
  auto mark = [&](const Conds& cs) {
    for (const auto& c : cs)
      if (c.kind == CondKind::kK || c.kind == CondKind::kKNot || c.kind == CondKind::kNotK ||
          c.kind == CondKind::kNotKNot)
        relevant_[c.id] = 1;
  };
  for (const auto& a : task_.actions()) {
    mark(a.pre);
    for (const auto& i : a.foralls) {
      mark(i.antecedent);
      mark(i.consequent);
    }
    for (const auto& ce : a.conditional) mark(ce.condition);
  }
  mark(task_.goal());
  for (const auto& i : task_.goal_foralls()) {
    mark(i.antecedent);
    mark(i.consequent);
  }
  // Through Kx inference, observing an atom of a set can decide a relevant atom of it.
  for (const auto& set : task_.kx_sets()) {
    bool any = false;
    for (auto [a, pos] : set.literals) any = any || relevant_[a];
    if (any)
      for (auto [a, pos] : set.literals) relevant_[a] = 1;
  }
  narrow_tiers();
  automatic_.clear();
  for (ActionId a = 0; a < static_cast<ActionId>(task_.actions().size()); ++a)
    if (task_.actions()[a].automatic) automatic_.push_back(a);
  // The closure's indexes: per atom, sized only in tasks with automatic actions (setup runs
  // for every plan, and stacking n = 200 has tens of thousands of atoms).
  const size_t closure_atoms = automatic_.empty() ? 0 : task_.num_atoms();
  rules_of_atom_.assign(closure_atoms, {});
  unindexed_rules_.clear();
  for (int r = 0; r < static_cast<int>(automatic_.size()); ++r) {
    const GroundAction& act = task_.actions()[automatic_[r]];
    bool atoms_only = act.foralls.empty();
    for (const Condition& c : act.pre) {
      if (c.is_atom_query())
        rules_of_atom_[c.id].push_back(r);
      else
        atoms_only = false;
    }
    if (!atoms_only) unindexed_rules_.push_back(r);
  }
  for (auto& rules : rules_of_atom_)
    rules.erase(std::unique(rules.begin(), rules.end()), rules.end());
  rule_queued_.assign(automatic_.size(), 0);
  effect_atoms_.assign(automatic_.empty() ? 0 : task_.actions().size(), {});
  for (size_t a = 0; a < effect_atoms_.size(); ++a) {
    auto& atoms = effect_atoms_[a];
    auto add = [&](const std::vector<Effect>& effects) {
      for (const Effect& e : effects)
        if (e.on_atom()) atoms.push_back(e.id);
    };
    add(task_.actions()[a].effects);
    for (const auto& ce : task_.actions()[a].conditional) add(ce.effects);
    std::sort(atoms.begin(), atoms.end());
    atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
  }
  closure_writes_.assign(closure_atoms, 0);
  for (ActionId a : automatic_)
    for (const Effect& e : task_.actions()[a].effects)
      if (e.on_atom()) closure_writes_[e.id] = 1;
  if (!automatic_.empty() && opt_.monotone_knowledge) {
    // Only Kx inference and the automatic rules (sound inference both) change the Kf of an
    // atom no step's effect names.
    std::vector<char> monotone(task_.num_atoms(), 1);
    auto unmark = [&](const std::vector<Effect>& effects) {
      for (const Effect& e : effects)
        if (e.kind == EffectKind::kAddKf || e.kind == EffectKind::kAddKfNot ||
            e.kind == EffectKind::kDelKf || e.kind == EffectKind::kDelKfNot)
          monotone[e.id] = 0;
    };
    for (const auto& a : task_.actions()) {
      if (a.automatic) continue;
      unmark(a.effects);
      for (const auto& ce : a.conditional) unmark(ce.effects);
    }
    ff_.set_monotone_atoms(std::move(monotone));
  }
  if (opt_.skip_known_branches) {
    std::vector<char> unforgotten(task_.num_atoms(), 1);
    bool listed = true;  // forall effects are not listed per atom: then none is marked
    auto unmark = [&](const std::vector<Effect>& effects) {
      for (const Effect& e : effects)
        if (e.kind == EffectKind::kDelKf || e.kind == EffectKind::kDelKfNot) unforgotten[e.id] = 0;
    };
    for (const auto& a : task_.actions()) {
      listed = listed && a.foralls.empty();
      unmark(a.effects);
      for (const auto& ce : a.conditional) unmark(ce.effects);
    }
    if (listed) ff_.set_unforgotten_atoms(std::move(unforgotten));
  }
  action_order_.resize(task_.actions().size());
  std::iota(action_order_.begin(), action_order_.end(), 0);
  atom_order_.resize(task_.num_atoms());
  std::iota(atom_order_.begin(), atom_order_.end(), 0);
  if (opt_.structural_ties) ranks_ = structural_ranks(relaxed_, init);
  if (opt_.goal_role_ties)
    ranks_ = goal_role_ranks(relaxed_, opt_.structural_ties ? &ranks_ : nullptr);
  if (opt_.structural_ties || opt_.goal_role_ties) {
    ff_.use_ranks(ranks_);
    std::sort(action_order_.begin(), action_order_.end(),
              [&](ActionId a, ActionId b) { return ranks_.action[a] < ranks_.action[b]; });
    std::sort(atom_order_.begin(), atom_order_.end(),
              [&](AtomId a, AtomId b) { return ranks_.atom[a] < ranks_.atom[b]; });
  }
  if (opt_.macros) index_schemas();
  kx_components();
  reuse_ok_ = opt_.reuse_subplans && (opt_.reuse_with_kx || task_.kx_sets().empty()) &&
              (automatic_.empty() || (opt_.reuse_with_closure && closure_keeps_reuse_sound()));
  // The reuse argument takes every state to be closed under Kx inference (true of every
  // state apply() and branch() produce); a start state given from outside may not be.
  if (!task_.kx_sets().empty()) {
    KnowledgeState closed = init;
    if (!apply_kx_inference(task_, closed) || !(closed == init)) reuse_ok_ = false;
  }
}

// Union-find over the Kx sets, joined by shared atoms.
void Planner::kx_components() {
  const auto& sets = task_.kx_sets();
  std::vector<int> parent(sets.size());
  for (size_t i = 0; i < sets.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (AtomId a = 0; a < task_.num_atoms(); ++a) {
    const auto& of = task_.kx_of_atom()[a];
    for (size_t k = 1; k < of.size(); ++k) parent[find(of[k])] = find(of[0]);
  }
  std::vector<int> comp_of_root(sets.size(), -1);
  comp_of_atom_.assign(task_.num_atoms(), -1);
  for (size_t i = 0; i < sets.size(); ++i) {
    int r = find(static_cast<int>(i));
    if (comp_of_root[r] < 0) {
      comp_of_root[r] = static_cast<int>(comp_sets_.size());
      comp_sets_.emplace_back();
      comp_atoms_.emplace_back();
    }
    int c = comp_of_root[r];
    comp_sets_[c].push_back(static_cast<int>(i));
    for (auto [a, pos] : sets[i].literals)
      if (comp_of_atom_[a] < 0) {
        comp_of_atom_[a] = c;
        comp_atoms_[c].push_back(a);
      }
  }
}

// The bytes of component c in s: Kf of its atoms, then the active bit of its sets.
void Planner::comp_sig(const KnowledgeState& s, int c, std::vector<uint8_t>& out) const {
  for (AtomId a : comp_atoms_[c]) out.push_back(static_cast<uint8_t>(s.kf(a)));
  for (int k : comp_sets_[c]) out.push_back(s.kx_active(k) ? 3 : 4);
}

uint64_t Planner::comp_hash(const KnowledgeState& s, int c) const {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t w) {
    h ^= w;
    h *= 1099511628211ull;
  };
  for (AtomId a : comp_atoms_[c]) mix(static_cast<uint64_t>(s.kf(a)));
  for (int k : comp_sets_[c]) mix(s.kx_active(k) ? 3 : 4);
  return h;
}

bool Planner::tier_goal(const KnowledgeState& s, int tier) {
  if (!holds_all(task_, tier_conds_[tier], s, &cache_)) return false;
  if (tier == last_tier())
    for (const auto& i : task_.goal_foralls())
      if (!holds(task_, i, s, &cache_)) return false;
  return true;
}

bool Planner::out_of_limits() {
  if (limit_hit_) return true;
  if (opt_.cancel && opt_.cancel->load(std::memory_order_relaxed)) {
    limit_hit_ = true;
    limit_reason_ = "cancelled";
  } else if (stats_.generated > opt_.node_limit) {
    limit_hit_ = true;
    limit_reason_ = "node limit reached";
  } else if ((++limit_checks_ & 63) == 0 &&
             std::chrono::duration<double>(Clock::now() - start_time_).count() >
                 opt_.time_limit_s) {
    limit_hit_ = true;
    limit_reason_ = "time limit reached";
  }
  return limit_hit_;
}

}  // namespace planner_internal

using planner_internal::Clock;
using planner_internal::Planner;

PlanResult plan(const Task& task, ExternOracle& oracle, const PlannerOptions& options) {
  Planner p(task, oracle, options, Clock::now());
  return p.run();
}

}  // namespace kvp::knowledge
