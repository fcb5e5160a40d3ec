// Planner: plateau-escaping macros for enforced hill-climbing (Coles & Smith, "Marvin", JAIR
// 2007). On the stack-clearing plateau of MOBILE MANIPULATION (the relaxation holds every
// block at once, so putting a block back looks as good as parking it) the breadth-first
// search of hill-climbing needs depth 4-5 through about n helpful moveCloseTo successors per
// level: O(n) evaluations per block, each O(n). The escape it finds (pickUp, moveCloseTo,
// checkFreeSpace, putDown) is the same for every block up to the objects involved, so it is
// generalised over its objects once and instantiated later from the current state's helpful
// actions: a handful of applicability tests and at most kMaxEvaluations evaluations instead of
// a plateau search. A macro is only taken when it strictly improves the heuristic, so the
// search keeps hill-climbing's guarantees (every move is applied with the semantics, and the
// breadth-first search runs as before whenever no macro improves).
#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "knowledge/planner_internal.h"

namespace kvp::knowledge::planner_internal {

namespace {
constexpr size_t kMaxMacros = 16;              // learnt per plan() call
constexpr size_t kMaxMacroLength = 8;          // longer escapes are not generalised
constexpr int kMaxEvaluations = 8;             // per try_macros call
constexpr long kInstantiationBudget = 20'000;  // candidate actions looked at per try_macros call
}  // namespace

void Planner::index_schemas() {
  std::unordered_map<std::string, int> id;
  const auto& acts = task_.actions();
  const size_t no = task_.objects().size();
  schema_of_.assign(acts.size(), -1);
  // In action_order_, so the candidates of every list come in rank order.
  for (ActionId a : action_order_) {
    auto [it, fresh] = id.emplace(acts[a].name, static_cast<int>(of_schema_.size()));
    if (fresh) {
      of_schema_.emplace_back();
      by_arg_.emplace_back(acts[a].args.size(), std::vector<std::vector<ActionId>>(no));
    }
    int s = it->second;
    schema_of_[a] = s;
    of_schema_[s].push_back(a);
    auto& pos = by_arg_[s];
    for (size_t i = 0; i < acts[a].args.size() && i < pos.size(); ++i)
      pos[i][acts[a].args[i]].push_back(a);
  }
}

// Greedy reduction (drop a move when the rest still applies and still improves on h), then
// generalisation: every object becomes a variable, numbered by first appearance.
void Planner::learn_macro(const KnowledgeState& from, const std::vector<Move>& moves, int h,
                          int tier) {
  if (!opt_.macros || moves.size() < 2 || moves.size() > kMaxMacroLength ||
      macros_.size() >= kMaxMacros)
    return;
  for (const auto& m : moves)
    if (m.action < 0) return;
  std::vector<ActionId> seq;
  for (const auto& m : moves) seq.push_back(m.action);
  auto improves = [&](const std::vector<ActionId>& cand) {
    KnowledgeState cur = from;
    for (ActionId a : cand) {
      if (!applicable(task_, a, cur, &cache_)) return false;
      cur = step(a, cur);
    }
    if (tier_goal(cur, tier)) return true;
    return ff_.evaluate(cur, tier_facts_[tier], nullptr) < h;
  };
  for (size_t i = 0; i < seq.size() && seq.size() > 2;) {
    std::vector<ActionId> cand = seq;
    cand.erase(cand.begin() + static_cast<long>(i));
    if (improves(cand))
      seq = std::move(cand);
    else
      ++i;
  }
  Macro mac;
  std::unordered_map<ObjectId, int> var;
  for (ActionId a : seq) {
    Macro::Step st;
    st.schema = schema_of_[a];
    for (ObjectId o : task_.actions()[a].args) {
      auto [it, fresh] = var.emplace(o, mac.num_vars);
      if (fresh) ++mac.num_vars;
      st.vars.push_back(it->second);
    }
    mac.steps.push_back(std::move(st));
  }
  if (std::find(macros_.begin(), macros_.end(), mac) == macros_.end())
    macros_.push_back(std::move(mac));
}

// Binds the macro's variables step by step: the next step is the one with the fewest
// candidates through an argument already bound (the per-argument index), so free variables
// are bound by the step that constrains them most (checkFreeSpace(?o, ?l2) binds ?l2 before
// moveCloseTo(?l2) is looked at). Distinct variables take distinct objects.
void Planner::instantiate(const Macro& m, std::vector<ObjectId>& binding,
                          std::vector<ActionId>& cur, size_t assigned,
                          std::vector<std::vector<ActionId>>& out, long& budget) {
  // `assigned` counts steps with a chosen action (cur[i] >= 0).
  if (budget <= 0 || out.size() >= static_cast<size_t>(kMaxEvaluations) * 4) return;
  if (assigned == m.steps.size()) {
    out.push_back(cur);
    return;
  }
  int best = -1;
  const std::vector<ActionId>* best_list = nullptr;
  for (size_t i = 0; i < m.steps.size(); ++i) {
    if (cur[i] >= 0) continue;
    const auto& st = m.steps[i];
    for (size_t k = 0; k < st.vars.size(); ++k) {
      ObjectId o = binding[st.vars[k]];
      if (o == kNoObject) continue;
      const auto& list = by_arg_[st.schema][k][o];
      if (!best_list || list.size() < best_list->size()) {
        best = static_cast<int>(i);
        best_list = &list;
      }
    }
  }
  if (best < 0) {
    // No bound argument in any open step: every action of the first open step's schema.
    for (size_t i = 0; i < m.steps.size() && best < 0; ++i)
      if (cur[i] < 0) best = static_cast<int>(i);
    best_list = &of_schema_[m.steps[best].schema];
  }
  const auto& st = m.steps[best];
  for (ActionId a : *best_list) {
    if (--budget <= 0) return;
    const auto& args = task_.actions()[a].args;
    std::vector<int> fresh;
    bool ok = true;
    for (size_t k = 0; k < st.vars.size() && ok; ++k) {
      ObjectId& b = binding[st.vars[k]];
      if (b == kNoObject) {
        if (std::find(binding.begin(), binding.end(), args[k]) != binding.end())
          ok = false;
        else {
          b = args[k];
          fresh.push_back(st.vars[k]);
        }
      } else if (b != args[k]) {
        ok = false;
      }
    }
    if (ok) {
      cur[best] = a;
      instantiate(m, binding, cur, assigned + 1, out, budget);
      cur[best] = -1;
    }
    for (int v : fresh) binding[v] = kNoObject;
    if (budget <= 0) return;
  }
}

std::optional<std::vector<Move>> Planner::try_macros(const KnowledgeState& s, int h,
                                                     const FFHeuristic::Helpful& help, int tier,
                                                     KnowledgeState& end, int& end_h,
                                                     FFHeuristic::Helpful& end_help) {
  if (macros_.empty()) return std::nullopt;
  // Most used first (stable: ties keep the order learnt).
  std::vector<size_t> order(macros_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return macros_[a].uses > macros_[b].uses; });
  int evaluations = 0;
  long budget = kInstantiationBudget;
  for (size_t mi : order) {
    Macro& m = macros_[mi];
    std::optional<std::vector<ActionId>> best;
    int best_h = h;
    KnowledgeState best_end;
    FFHeuristic::Helpful best_help;
    for (ActionId first : help.actions) {
      if (schema_of_[first] != m.steps[0].schema) continue;
      if (evaluations >= kMaxEvaluations || budget <= 0 || out_of_limits()) break;
      std::vector<ObjectId> binding(m.num_vars, kNoObject);
      bool ok = true;
      const auto& args = task_.actions()[first].args;
      for (size_t k = 0; k < args.size() && ok; ++k) {
        ObjectId& b = binding[m.steps[0].vars[k]];
        if (b == kNoObject && std::find(binding.begin(), binding.end(), args[k]) == binding.end())
          b = args[k];
        else if (b != args[k])
          ok = false;
      }
      if (!ok) continue;
      std::vector<std::vector<ActionId>> inst;
      std::vector<ActionId> work(m.steps.size(), -1);
      work[0] = first;
      instantiate(m, binding, work, 1, inst, budget);
      for (const auto& seq : inst) {
        if (evaluations >= kMaxEvaluations) break;
        KnowledgeState cur = s;
        bool applies = true;
        for (ActionId a : seq) {
          if (!applicable(task_, a, cur, &cache_)) {
            applies = false;
            break;
          }
          cur = step(a, cur);
        }
        if (!applies || cur == s || (!dead_.empty() && dead_.count(cur))) continue;
        ++stats_.generated;
        if (tier_goal(cur, tier)) {
          best = seq;
          best_h = 0;
          best_end = std::move(cur);
          best_help = {};
          break;
        }
        FFHeuristic::Helpful nh;
        ++evaluations;
        int hv = ff_.evaluate(cur, tier_facts_[tier], &nh);
        if (hv < best_h) {
          best = seq;
          best_h = hv;
          best_end = std::move(cur);
          best_help = std::move(nh);
        }
      }
      if (best && best_h == 0) break;
    }
    if (best) {
      ++m.uses;
      end = std::move(best_end);
      end_h = best_h;
      end_help = std::move(best_help);
      std::vector<Move> moves;
      for (ActionId a : *best) moves.push_back(Move{a, -1, false, 0});
      return moves;
    }
  }
  return std::nullopt;
}

}  // namespace kvp::knowledge::planner_internal
