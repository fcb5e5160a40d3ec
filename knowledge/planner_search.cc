// Planner: successor generation and the linear searches (enforced hill-climbing, best-first).
#include "knowledge/planner_internal.h"

#include <algorithm>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace kvp::knowledge::planner_internal {

// ---- automatic actions --------------------------------------------------------------

namespace {

// A fast first test of a rule's precondition: false as soon as a K / !K literal fails. Other
// kinds of conditions are left to applicable().
bool literal_pre_holds(const std::vector<Condition>& pre, const KnowledgeState& s) {
  for (const Condition& c : pre) {
    switch (c.kind) {
      case CondKind::kK:
        if (s.kf(c.id) != Truth::kTrue) return false;
        break;
      case CondKind::kKNot:
        if (s.kf(c.id) != Truth::kFalse) return false;
        break;
      case CondKind::kNotK:
        if (s.kf(c.id) == Truth::kTrue) return false;
        break;
      case CondKind::kNotKNot:
        if (s.kf(c.id) == Truth::kFalse) return false;
        break;
      default:
        break;
    }
  }
  return true;
}

}  // namespace

// Applies rule r (an index in automatic_) if it is applicable and changes something, keeping
// the state before in `prev` (if not null) when it does; false when it was a contradiction.
bool Planner::try_rule(int r, KnowledgeState& s, bool& fired, KnowledgeState* prev) {
  fired = false;
  const ActionId a = automatic_[r];
  const GroundAction& act = task_.actions()[a];
  if (!literal_pre_holds(act.pre, s)) return true;
  if (act.in_relaxation) {
    // Cheap test first: a rule whose conclusions are all known changes nothing.
    bool known = true;
    for (const Effect& e : act.effects)
      known = known && ((e.kind == EffectKind::kAddKf && s.kf(e.id) == Truth::kTrue) ||
                        (e.kind == EffectKind::kAddKfNot && s.kf(e.id) == Truth::kFalse));
    if (known) return true;
  }
  if (!applicable(task_, a, s, &cache_)) return true;
  // A rule concluding the opposite of what is known: the knowledge is contradictory (the
  // rules are sound inference). Applied, two such rules would undo each other forever.
  for (const Effect& e : act.effects)
    if ((e.kind == EffectKind::kAddKf && s.kf(e.id) == Truth::kFalse) ||
        (e.kind == EffectKind::kAddKfNot && s.kf(e.id) == Truth::kTrue))
      return false;
  KnowledgeState n = apply(task_, a, s, &cache_);
  if (prev) *prev = std::move(s);
  s = std::move(n);
  fired = true;
  return act.in_relaxation;
}

bool Planner::close(KnowledgeState& s) {
  if (automatic_.empty()) return true;
  // Rules only add knowledge, so passes until none changes the state reach the fixpoint.
  for (bool fired = true; fired;) {
    fired = false;
    for (int r = 0; r < static_cast<int>(automatic_.size()); ++r) {
      bool f = false;
      if (!try_rule(r, s, f, nullptr)) return false;
      fired = fired || f;
    }
  }
  return true;
}

bool Planner::close_after(const KnowledgeState& before, KnowledgeState& s,
                          std::span<const AtomId> touched, std::vector<int>* fired_rules) {
  if (automatic_.empty()) return true;
  rule_work_.clear();
  auto queue_rule = [&](int r) {
    if (rule_queued_[r]) return;
    rule_queued_[r] = 1;
    rule_work_.push_back(r);
  };
  // The readers of x and of every atom Kx inference may have changed with it, where their
  // knowledge differs.
  auto queue_changed = [&](AtomId x, const KnowledgeState& from, const KnowledgeState& to) {
    auto one = [&](AtomId y) {
      if (from.kf(y) != to.kf(y) || from.kw(y) != to.kw(y))
        for (int r : rules_of_atom_[y]) queue_rule(r);
    };
    if (comp_of_atom_[x] < 0) {
      one(x);
      return;
    }
    for (AtomId y : comp_atoms_[comp_of_atom_[x]]) one(y);
  };
  for (AtomId x : touched) queue_changed(x, before, s);
  for (int r : unindexed_rules_) queue_rule(r);
  bool ok = true;
  KnowledgeState prev;
  while (!rule_work_.empty()) {
    const int r = rule_work_.back();
    rule_work_.pop_back();
    rule_queued_[r] = 0;
    if (!ok) continue;  // drains the queue flags
    bool fired = false;
    if (!try_rule(r, s, fired, &prev)) ok = false;
    if (!fired || !ok) continue;
    if (fired_rules) fired_rules->push_back(r);
    for (const Effect& e : task_.actions()[automatic_[r]].effects) queue_changed(e.id, prev, s);
    for (int u : unindexed_rules_) queue_rule(u);
  }
  return ok;
}

KnowledgeState Planner::step(ActionId a, const KnowledgeState& s) {
  KnowledgeState n = apply(task_, a, s, &cache_);
  // A contradiction after an action (only under an approximated translation) keeps the goal
  // the ex-falso rule declared, as when the rule was a step.
  if (!automatic_.empty()) close_after(s, n, effect_atoms_[a]);
  return n;
}

std::optional<KnowledgeState> Planner::outcome(const KnowledgeState& s, AtomId p, bool v) {
  auto n = branch(task_, s, p, v);
  // A span over p: no allocation per branch (every task comes here, most without rules).
  if (n && !close_after(s, *n, std::span<const AtomId>(&p, 1))) return std::nullopt;
  return n;
}

// ---- successors ---------------------------------------------------------------------

bool Planner::branch_allowed(const KnowledgeState& s, AtomId p, bool v) {
  if (!(*branch_atoms_)[p] || !can_branch(s, p)) return false;
  if (dead_.empty()) return true;
  auto other = outcome(s, p, !v);
  return !other || !dead_.count(*other);
}

template <typename F>
void Planner::successors(const KnowledgeState& s, const FFHeuristic::Helpful* only, F&& f) {
  auto try_action = [&](ActionId a) {
    if (task_.actions()[a].automatic || (moves_ && !(*moves_)[a]) ||
        !applicable(task_, a, s, &cache_))
      return;
    KnowledgeState n = step(a, s);
    f(Move{a, -1, false, 0}, std::move(n));
  };
  auto try_branch = [&](AtomId p) {
    for (bool v : {true, false}) {
      if (!branch_allowed(s, p, v)) continue;
      auto n = outcome(s, p, v);
      if (n) f(Move{-1, p, v, 0}, std::move(*n));
    }
  };
  if (only) {
    for (ActionId a : only->actions) try_action(a);
    for (AtomId p : only->branches) try_branch(p);
    return;
  }
  for (ActionId a : action_order_) try_action(a);
  for (AtomId p : atom_order_)
    if ((*branch_atoms_)[p] && can_branch(s, p)) try_branch(p);
}

// ---- linear search ------------------------------------------------------------------

Path Planner::reconstruct(const std::vector<Node>& nodes, int i, int reuse) {
  Path p;
  p.end = nodes[i].state;
  p.reuse = reuse;
  for (; nodes[i].parent >= 0; i = nodes[i].parent) p.moves.push_back(nodes[i].move);
  std::reverse(p.moves.begin(), p.moves.end());
  return p;
}

void Planner::note_memory(size_t states, size_t bytes_each) {
  size_t bytes = states * (bytes_each + 48) + tree_.nodes().size() * sizeof(PlanNode);
  stats_.peak_memory_bytes = std::max(stats_.peak_memory_bytes, bytes);
}

namespace {
constexpr size_t kFullPassNodes = 500;
}  // namespace

// Enforced hill-climbing with helpful actions (FF): breadth-first from the current state
// through helpful successors until a strictly better heuristic value.
std::optional<Path> Planner::hill_climb(const KnowledgeState& start, int tier, bool reuse) {
  const auto& goal = tier_facts_[tier];
  FFHeuristic::Helpful helpful;
  int h = ff_.evaluate(start, goal, &helpful);
  if (h == FFHeuristic::kInfinity) return std::nullopt;
  Path total;
  total.end = start;
  size_t state_bytes = start.memory_bytes();
  const bool macros = opt_.macros && !reuse;
  while (true) {
    if (macros) {
      KnowledgeState mend;
      int mh = h;
      FFHeuristic::Helpful mhelp;
      if (auto ms = try_macros(total.end, h, helpful, tier, mend, mh, mhelp)) {
        ++stats_.expanded;
        for (auto& m : *ms) total.moves.push_back(m);
        total.end = std::move(mend);
        if (tier_goal(total.end, tier)) return total;
        h = mh;
        helpful = std::move(mhelp);
        if (h == 0) return std::nullopt;
        continue;
      }
    }
    std::vector<Node> nodes;
    std::vector<FFHeuristic::Helpful> help;
    std::unordered_set<KnowledgeState, StateHash> seen;
    std::optional<int> improved;
    int improved_reuse = -1;
    int improved_h = h;
    // Pass 0: helpful successors only (FF). Pass 1, with macros on: when pass 0 ends without
    // an improvement, every successor, for at most kFullPassNodes states, before giving up to
    // best-first search from the start of the tier (with macros the climb gets further before
    // it is stuck, and some escapes need a non-helpful move; permuted reverse n=30: 7197 ->
    // 1104 expansions; a bound of 2000 found escapes that cost random n=10 seed 3 two more
    // pick-ups).
    for (int pass = 0; pass < (macros ? 2 : 1) && !improved; ++pass) {
      nodes.assign(1, Node{total.end, -1, {}});
      help.assign(1, helpful);
      seen.clear();
      seen.insert(total.end);
      for (size_t qi = 0; qi < nodes.size() && !improved; ++qi) {
        if (out_of_limits()) return std::nullopt;
        if (pass == 1 && nodes.size() > kFullPassNodes) break;
        ++stats_.expanded;
        KnowledgeState cur = nodes[qi].state;
        FFHeuristic::Helpful cur_help = help[qi];
        successors(cur, pass == 0 ? &cur_help : nullptr, [&](const Move& m, KnowledgeState&& n) {
          // One hash per successor: insert() both tests and records it.
          if (improved || (!dead_.empty() && dead_.count(n)) || !seen.insert(n).second) return;
          ++stats_.generated;
          nodes.push_back({std::move(n), static_cast<int>(qi), m});
          const KnowledgeState& ns = nodes.back().state;
          int idx = static_cast<int>(nodes.size()) - 1;
          if (tier_goal(ns, tier)) {
            improved = idx;
            improved_h = 0;
            help.emplace_back();
            return;
          }
          if (reuse) {
            int r = find_reuse(ns);
            if (r >= 0) {
              improved = idx;
              improved_reuse = r;
              help.emplace_back();
              return;
            }
          }
          FFHeuristic::Helpful nh;
          int hv = ff_.evaluate(ns, goal, &nh);
          help.push_back(std::move(nh));
          if (hv < h) {
            improved = idx;
            improved_h = hv;
          }
        });
        note_memory(nodes.size() + seen.size(), state_bytes);
        // A state whose helpful successors are all dead is skipped silently: BFS continues.
      }
    }
    if (!improved) return std::nullopt;
    Path seg = reconstruct(nodes, *improved, improved_reuse);
    if (macros && improved_reuse < 0) learn_macro(total.end, seg.moves, h, tier);
    for (auto& m : seg.moves) total.moves.push_back(m);
    total.end = std::move(seg.end);
    if (improved_reuse >= 0) {
      total.reuse = improved_reuse;
      return total;
    }
    if (improved_h == 0 && tier_goal(total.end, tier)) return total;
    h = improved_h;
    helpful = std::move(help[*improved]);
    if (h == 0) {
      // h = 0 but the goal does not hold (a negative query): no guidance left.
      return std::nullopt;
    }
  }
}

// Greedy best-first search, eager evaluation, helpful successors first on ties. Complete on
// the finite determinized state space; `exhausted` reports a full search without a plan.
std::optional<Path> Planner::best_first(const KnowledgeState& start, int tier, bool reuse,
                                        bool& exhausted) {
  exhausted = false;
  const auto& goal = tier_facts_[tier];
  std::vector<Node> nodes{{start, -1, {}}};
  std::unordered_map<KnowledgeState, int, StateHash> closed{{start, 0}};
  // (h, not helpful, id): smallest first.
  using Key = std::tuple<int, int, int>;
  std::priority_queue<Key, std::vector<Key>, std::greater<>> open;
  std::vector<FFHeuristic::Helpful> help(1);
  int h0 = ff_.evaluate(start, goal, &help[0]);
  open.push({h0 == FFHeuristic::kInfinity ? FFHeuristic::kInfinity - 1 : h0, 0, 0});
  size_t state_bytes = start.memory_bytes();
  while (!open.empty()) {
    if (out_of_limits()) return std::nullopt;
    auto [h, nh, id] = open.top();
    open.pop();
    ++stats_.expanded;
    KnowledgeState cur = nodes[id].state;
    FFHeuristic::Helpful cur_help = std::move(help[id]);
    std::optional<Path> found;
    successors(cur, nullptr, [&](const Move& m, KnowledgeState&& n) {
      // Limits are also checked per successor: on large tasks (cloghuge) one expansion
      // evaluates hundreds of successors and takes longer than the 0.5 s a limit allows.
      if (found || out_of_limits() || (!dead_.empty() && dead_.count(n))) return;
      int idx = static_cast<int>(nodes.size());
      if (!closed.emplace(n, idx).second) return;
      ++stats_.generated;
      nodes.push_back({std::move(n), id, m});
      help.emplace_back();
      const KnowledgeState& ns = nodes.back().state;
      if (tier_goal(ns, tier)) {
        found = reconstruct(nodes, idx, -1);
        return;
      }
      if (reuse) {
        int r = find_reuse(ns);
        if (r >= 0) {
          found = reconstruct(nodes, idx, r);
          return;
        }
      }
      int hv = ff_.evaluate(ns, goal, &help[idx]);
      bool preferred = (m.action >= 0 && std::find(cur_help.actions.begin(), cur_help.actions.end(),
                                                   m.action) != cur_help.actions.end()) ||
                       (m.atom >= 0 && std::find(cur_help.branches.begin(), cur_help.branches.end(),
                                                 m.atom) != cur_help.branches.end());
      // Relaxed dead ends are explored last, not pruned: the relaxation of forallK is not
      // admissible for reachability.
      open.push(
          {hv == FFHeuristic::kInfinity ? FFHeuristic::kInfinity - 1 : hv, preferred ? 0 : 1, idx});
    });
    note_memory(nodes.size() * 2, state_bytes);
    if (found) return found;
  }
  exhausted = true;
  return std::nullopt;
}

std::optional<Path> Planner::find_path(const KnowledgeState& start, int tier, bool reuse,
                                       bool& exhausted) {
  ++stats_.searches;
  exhausted = false;
  use_tier(tier);
  if (tier_goal(start, tier)) return Path{{}, start, -1};
  if (reuse) {
    int r = find_reuse(start);
    if (r >= 0) return Path{{}, start, r};
  }
  if (opt_.hill_climbing) {
    auto p = hill_climb(start, tier, reuse);
    if (p || limit_hit_) return p;
    ++stats_.gbfs_fallbacks;
  }
  return best_first(start, tier, reuse, exhausted);
}

}  // namespace kvp::knowledge::planner_internal
