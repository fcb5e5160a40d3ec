#include "knowledge/planner.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "knowledge/goal_agenda.h"
#include "knowledge/relaxation.h"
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

namespace {

using Clock = std::chrono::steady_clock;

// One edge of a determinized search: an action, or one outcome of a branch.
struct Move {
  ActionId action = -1;
  AtomId atom = -1;
  bool outcome = false;
  int tier = 0;
};

struct Path {
  std::vector<Move> moves;
  KnowledgeState end;
  int reuse = -1;  // plan node the path continues into, -1: it reaches its goal
};

using Conds = std::vector<Condition>;

// When a solved sub-plan may be reused from another state: `w` holds there, and the state
// agrees with the one the node was built in on every Kx component in `comps` (the active bit
// of each set, the Kf of each atom; `sig` holds those bytes, `hash` one hash per component).
// A Kx component is a maximal group of Kx sets linked by shared atoms: Kx inference reads and
// writes nothing outside one component, so a sub-plan whose conditions, regressed, mention no
// atom of a component does not depend on it.
struct ReuseCond {
  Conds w;
  std::vector<int> comps;  // sorted
  std::vector<uint64_t> hash;
  std::vector<uint8_t> sig;
};

class Planner {
 public:
  // `start`: when plan() was called, so times and the time limit include building the
  // relaxation.
  Planner(const Task& task, ExternOracle& oracle, const PlannerOptions& opt,
          Clock::time_point start)
      : task_(task),
        opt_(opt),
        cache_(task, oracle),
        relaxed_(task),
        ff_(relaxed_),
        start_time_(start) {}

  PlanResult run() {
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
    // A goal query that no state can satisfy (e.g. decided false while grounding, or a value
    // no effect produces) needs no search.
    for (size_t g = 0; g < task_.goal().size(); ++g)
      if (relaxed_.goal_facts()[g] == RelaxedTask::kImpossible &&
          !holds(task_, task_.goal()[g], *init, &cache_)) {
        result.status = PlanStatus::kUnsolvable;
        result.reason = "goal " + task_.condition_name(task_.goal()[g]) + " can never hold";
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
      result.reason = limit_reason_;
    } else {
      result.status = PlanStatus::kUnsolvable;
      result.reason = "search space exhausted: no contingent plan exists";
    }
    return result;
  }

 private:
  std::optional<KnowledgeState> consistent_initial_state() {
    KnowledgeState s = task_.initial_state();
    // initial_state() retires contradictory sets; check them on the raw databases.
    KnowledgeState raw(task_.num_atoms(), task_.num_terms(),
                       static_cast<int>(task_.kx_sets().size()));
    for (auto [a, v] : task_.initial().kf_atoms) raw.set_kf(a, v ? Truth::kTrue : Truth::kFalse);
    for (int i = 0; i < static_cast<int>(task_.kx_sets().size()); ++i) raw.set_kx_active(i, true);
    if (!apply_kx_inference(task_, raw)) return std::nullopt;
    return s;
  }

  void setup(const KnowledgeState& init) {
    if (opt_.goal_agenda) {
      tiers_ = goal_agenda(relaxed_, init);
    } else {
      std::vector<int> all;
      for (int i = 0; i < static_cast<int>(task_.goal().size()); ++i) all.push_back(i);
      tiers_ = {all};
    }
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
    reuse_ok_ = opt_.reuse_subplans && (opt_.reuse_with_kx || task_.kx_sets().empty());
    kx_components();
    // The reuse argument takes every state to be closed under Kx inference (true of every
    // state apply() and branch() produce); a start state given from outside may not be.
    if (!task_.kx_sets().empty()) {
      KnowledgeState closed = init;
      if (!apply_kx_inference(task_, closed) || !(closed == init)) reuse_ok_ = false;
    }
  }

  // Union-find over the Kx sets, joined by shared atoms.
  void kx_components() {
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
  void comp_sig(const KnowledgeState& s, int c, std::vector<uint8_t>& out) const {
    for (AtomId a : comp_atoms_[c]) out.push_back(static_cast<uint8_t>(s.kf(a)));
    for (int k : comp_sets_[c]) out.push_back(s.kx_active(k) ? 3 : 4);
  }
  uint64_t comp_hash(const KnowledgeState& s, int c) const {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&](uint64_t w) {
      h ^= w;
      h *= 1099511628211ull;
    };
    for (AtomId a : comp_atoms_[c]) mix(static_cast<uint64_t>(s.kf(a)));
    for (int k : comp_sets_[c]) mix(s.kx_active(k) ? 3 : 4);
    return h;
  }

  int last_tier() const { return static_cast<int>(tiers_.size()) - 1; }

  bool tier_goal(const KnowledgeState& s, int tier) {
    if (!holds_all(task_, tier_conds_[tier], s, &cache_)) return false;
    if (tier == last_tier())
      for (const auto& i : task_.goal_foralls())
        if (!holds(task_, i, s, &cache_)) return false;
    return true;
  }

  bool out_of_limits() {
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

  // ---- plan nodes and their weakest conditions (for reuse) -------------------------------

  int add_node(PlanNode n, std::optional<ReuseCond> w) {
    int id = tree_.add(std::move(n));
    if (w) {
      auto& c = w->w;
      std::sort(c.begin(), c.end(), [](const Condition& a, const Condition& b) {
        return std::tie(a.kind, a.id, a.value) < std::tie(b.kind, b.id, b.value);
      });
      c.erase(std::unique(c.begin(), c.end()), c.end());
    }
    w_.push_back(std::move(w));
    if (w_.back()) candidates_.push_back(id);
    return id;
  }

  std::optional<ReuseCond> goal_w() {
    if (!reuse_ok_ || !task_.goal_foralls().empty()) return std::nullopt;
    for (const auto& c : task_.goal())
      if (c.is_extern()) return std::nullopt;
    return ReuseCond{task_.goal(), {}, {}, {}};
  }

  // The reuse condition `w` plus the state of the components `comps` in s.
  ReuseCond make_cond(Conds w, std::vector<int> comps, const KnowledgeState& s) {
    std::sort(comps.begin(), comps.end());
    comps.erase(std::unique(comps.begin(), comps.end()), comps.end());
    ReuseCond r{std::move(w), std::move(comps), {}, {}};
    for (int c : r.comps) {
      r.hash.push_back(comp_hash(s, c));
      comp_sig(s, c, r.sig);
    }
    return r;
  }

  // `hashes`: comp_hash of every component in s, or null (computed here).
  bool comps_match(const ReuseCond& r, const KnowledgeState& s,
                   const std::vector<uint64_t>* hashes) const {
    for (size_t k = 0; k < r.comps.size(); ++k)
      if ((hashes ? (*hashes)[r.comps[k]] : comp_hash(s, r.comps[k])) != r.hash[k]) return false;
    size_t off = 0;
    for (int c : r.comps) {
      for (AtomId a : comp_atoms_[c])
        if (static_cast<uint8_t>(s.kf(a)) != r.sig[off++]) return false;
      for (int k : comp_sets_[c])
        if ((s.kx_active(k) ? 3 : 4) != r.sig[off++]) return false;
    }
    return true;
  }

  bool reusable(int node, const KnowledgeState& s) {
    const auto& r = w_[node];
    return r && comps_match(*r, s, nullptr) && holds_all(task_, r->w, s, &cache_);
  }

  // Prepares the regression of `next` (the successor's condition; `post` is the state the
  // step or branch leads to, from which the successor must be reusable). A query on an atom of
  // a Kx component is decided by the component's state (Kf and Kw once the atom is known), and
  // that state after the step is a function of its state before (effects and Kx inference
  // stay inside components; conditional effects are pinned by the caller): such a query is
  // dropped and its component pinned instead. The other queries go to `rest` to be regressed.
  bool absorb(int next, const KnowledgeState& post, Conds& rest, std::vector<int>& comps) {
    if (!reusable(next, post)) return false;
    const ReuseCond& r = *w_[next];
    comps.insert(comps.end(), r.comps.begin(), r.comps.end());
    for (const auto& c : r.w) {
      if (c.is_atom_query() && comp_of_atom_[c.id] >= 0) {
        comps.push_back(comp_of_atom_[c.id]);
        bool kw = c.kind == CondKind::kKw || c.kind == CondKind::kNotKw;
        // An unknown atom stays unknown through the step, and its Kw bit is not touched by Kx
        // inference: Kw queries on it are regressed like any other.
        if (!kw || post.kf(c.id) != Truth::kUnknown) continue;
      }
      rest.push_back(c);
    }
    return true;
  }

  // Conditions that pin atom a to its value in s (Kf and Kw).
  void exact_atom(AtomId a, const KnowledgeState& s, bool with_kw, Conds& out) {
    switch (s.kf(a)) {
      case Truth::kTrue:
        out.push_back(Condition::k(a));
        return;
      case Truth::kFalse:
        out.push_back(Condition::k_not(a));
        return;
      case Truth::kUnknown:
        out.push_back(Condition::not_k(a));
        out.push_back(Condition::not_k_not(a));
        if (with_kw) out.push_back(s.kw(a) ? Condition::kw(a) : Condition::not_kw(a));
        return;
    }
  }

  // Weakest condition (sufficient, not necessary) under which the step's sub-plan works:
  // regression of the successor's condition through the action, made exact wherever the
  // outcome of an effect depends on the state. `s` is the state before the step, `post` the
  // state after it.
  std::optional<ReuseCond> step_w(ActionId id, const KnowledgeState& s, const KnowledgeState& post,
                                  int next) {
    if (!w_[next]) return std::nullopt;
    const GroundAction& a = task_.actions()[id];
    if (!a.foralls.empty()) return std::nullopt;
    Conds rest;
    std::vector<int> comps;
    if (!absorb(next, post, rest, comps)) return std::nullopt;
    Conds w;
    std::vector<const std::vector<Effect>*> fired{&a.effects};
    for (const auto& ce : a.conditional) {
      bool on = true;
      for (const auto& q : ce.condition) {
        if (q.is_extern()) return std::nullopt;
        if (holds(task_, q, s, &cache_)) {
          w.push_back(q);
        } else {
          w.push_back(*q.negation());
          on = false;
        }
      }
      if (on) fired.push_back(&ce.effects);
    }
    std::unordered_set<AtomId> atoms;
    std::unordered_map<TermId, bool> terms;  // term -> set by kSetValue
    for (const auto* l : fired)
      for (const auto& e : *l) {
        if (e.on_atom())
          atoms.insert(e.id);
        else
          terms[e.id] = terms[e.id] || e.kind == EffectKind::kSetValue;
      }
    for (const auto& c : rest) {
      if (c.is_atom_query() && atoms.count(c.id)) {
        exact_atom(c.id, s, false, w);
      } else if (c.is_term_query() && terms.count(c.id)) {
        if (terms[c.id]) continue;  // the value is set: the condition follows from the step
        if (s.value(c.id) == kNoObject) return std::nullopt;
        w.push_back(Condition::k_eq(c.id, s.value(c.id)));
      } else {
        w.push_back(c);
      }
    }
    for (const auto& c : a.pre) {
      if (!c.is_extern()) {
        w.push_back(c);
        continue;
      }
      const auto& fp = cache_.footprint(c.id);
      if (!fp) return std::nullopt;
      for (AtomId x : fp->atoms) exact_atom(x, s, true, w);
      for (TermId t : fp->terms) {
        if (s.value(t) != kNoObject)
          w.push_back(Condition::k_eq(t, s.value(t)));
        else if (s.kv(t))
          return std::nullopt;
        else
          w.push_back(Condition::not_kv(t));
      }
    }
    return make_cond(std::move(w), std::move(comps), s);
  }

  // `s`: the state of the branch; `st_t` / `st_f`: its outcomes (null when impossible).
  std::optional<ReuseCond> branch_w(AtomId p, int t, int f, const KnowledgeState& s,
                                    const KnowledgeState* st_t, const KnowledgeState* st_f) {
    Conds w{Condition::kw(p)};
    std::vector<int> comps;
    // Which outcomes are possible depends only on p's component (pinned here).
    const int cp = comp_of_atom_[p];
    if (cp >= 0) comps.push_back(cp);
    for (auto [c, st] : {std::pair{t, st_t}, std::pair{f, st_f}}) {
      if (c < 0 || st == nullptr) {
        if (cp < 0) return std::nullopt;
        continue;
      }
      Conds rest;
      if (!absorb(c, *st, rest, comps)) return std::nullopt;
      for (const auto& x : rest)
        if (!(x.is_atom_query() && x.id == p)) w.push_back(x);
    }
    return make_cond(std::move(w), std::move(comps), s);
  }

  int find_reuse(const KnowledgeState& s) {
    std::vector<uint64_t> hashes;
    for (size_t c = 0; c < comp_atoms_.size(); ++c)
      hashes.push_back(comp_hash(s, static_cast<int>(c)));
    for (auto it = candidates_.rbegin(); it != candidates_.rend(); ++it) {
      const ReuseCond& r = *w_[*it];
      if (comps_match(r, s, &hashes) && holds_all(task_, r.w, s, &cache_)) return *it;
    }
    return -1;
  }

  // ---- successors ---------------------------------------------------------------------

  bool branch_allowed(const KnowledgeState& s, AtomId p, bool v) {
    if (!relevant_[p] || !can_branch(s, p)) return false;
    if (dead_.empty()) return true;
    auto other = branch(task_, s, p, !v);
    return !other || !dead_.count(*other);
  }

  template <typename F>
  void successors(const KnowledgeState& s, const FFHeuristic::Helpful* only, F&& f) {
    auto try_action = [&](ActionId a) {
      if (!applicable(task_, a, s, &cache_)) return;
      KnowledgeState n = apply(task_, a, s, &cache_);
      f(Move{a, -1, false, 0}, std::move(n));
    };
    auto try_branch = [&](AtomId p) {
      for (bool v : {true, false}) {
        if (!branch_allowed(s, p, v)) continue;
        auto n = branch(task_, s, p, v);
        if (n) f(Move{-1, p, v, 0}, std::move(*n));
      }
    };
    if (only) {
      for (ActionId a : only->actions) try_action(a);
      for (AtomId p : only->branches) try_branch(p);
      return;
    }
    for (ActionId a = 0; a < static_cast<ActionId>(task_.actions().size()); ++a) try_action(a);
    for (AtomId p = 0; p < task_.num_atoms(); ++p)
      if (relevant_[p] && can_branch(s, p)) try_branch(p);
  }

  // ---- linear search --------------------------------------------------------------------

  struct Node {
    KnowledgeState state;
    int parent;
    Move move;
  };

  Path reconstruct(const std::vector<Node>& nodes, int i, int reuse) {
    Path p;
    p.end = nodes[i].state;
    p.reuse = reuse;
    for (; nodes[i].parent >= 0; i = nodes[i].parent) p.moves.push_back(nodes[i].move);
    std::reverse(p.moves.begin(), p.moves.end());
    return p;
  }

  void note_memory(size_t states, size_t bytes_each) {
    size_t bytes = states * (bytes_each + 48) + tree_.nodes().size() * sizeof(PlanNode);
    stats_.peak_memory_bytes = std::max(stats_.peak_memory_bytes, bytes);
  }

  // Enforced hill-climbing with helpful actions (FF): breadth-first from the current state
  // through helpful successors until a strictly better heuristic value.
  std::optional<Path> hill_climb(const KnowledgeState& start, int tier, bool reuse) {
    const auto& goal = tier_facts_[tier];
    FFHeuristic::Helpful helpful;
    int h = ff_.evaluate(start, goal, &helpful);
    if (h == FFHeuristic::kInfinity) return std::nullopt;
    Path total;
    total.end = start;
    size_t state_bytes = start.memory_bytes();
    while (true) {
      std::vector<Node> nodes{{total.end, -1, {}}};
      std::vector<FFHeuristic::Helpful> help{helpful};
      std::unordered_set<KnowledgeState, StateHash> seen{total.end};
      std::optional<int> improved;
      int improved_reuse = -1;
      int improved_h = h;
      for (size_t qi = 0; qi < nodes.size() && !improved; ++qi) {
        if (out_of_limits()) return std::nullopt;
        ++stats_.expanded;
        KnowledgeState cur = nodes[qi].state;
        FFHeuristic::Helpful cur_help = help[qi];
        successors(cur, &cur_help, [&](const Move& m, KnowledgeState&& n) {
          if (improved || seen.count(n) || dead_.count(n)) return;
          ++stats_.generated;
          seen.insert(n);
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
      if (!improved) return std::nullopt;
      Path seg = reconstruct(nodes, *improved, improved_reuse);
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
  std::optional<Path> best_first(const KnowledgeState& start, int tier, bool reuse,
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
        if (found || closed.count(n) || dead_.count(n)) return;
        ++stats_.generated;
        int idx = static_cast<int>(nodes.size());
        closed.emplace(n, idx);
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
        bool preferred =
            (m.action >= 0 &&
             std::binary_search(cur_help.actions.begin(), cur_help.actions.end(), m.action)) ||
            (m.atom >= 0 && std::find(cur_help.branches.begin(), cur_help.branches.end(), m.atom) !=
                                cur_help.branches.end());
        // Relaxed dead ends are explored last, not pruned: the relaxation of forallK is not
        // admissible for reachability.
        open.push({hv == FFHeuristic::kInfinity ? FFHeuristic::kInfinity - 1 : hv,
                   preferred ? 0 : 1, idx});
      });
      note_memory(nodes.size() * 2, state_bytes);
      if (found) return found;
    }
    exhausted = true;
    return std::nullopt;
  }

  std::optional<Path> find_path(const KnowledgeState& start, int tier, bool reuse,
                                bool& exhausted) {
    ++stats_.searches;
    exhausted = false;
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

  // ---- AND-OR: linear plans per branch, other outcomes solved recursively -------------

  std::optional<int> solve(const KnowledgeState& s, int tier, int depth) {
    if (limit_hit_ || dead_.count(s)) return std::nullopt;
    if (goal_holds(task_, s, &cache_)) return goal_node_;
    // Outcomes can lead back to a state being solved further up (e.g. sensing, then losing the
    // knowledge again): the recursion has no cycle check, so it is bounded instead of
    // overflowing the stack.
    if (depth > kMaxBranchNesting) {
      limit_hit_ = true;
      limit_reason_ = "branch nesting limit reached";
      return std::nullopt;
    }
    bool reuse = reuse_ok_ && depth > 0;
    if (reuse) {
      int r = find_reuse(s);
      if (r >= 0) {
        ++stats_.reused;
        return r;
      }
    }
    for (int attempt = 0; attempt < 10000; ++attempt) {
      Path path;
      path.end = s;
      bool ok = true, exhausted = false;
      for (int j = tier; j <= last_tier(); ++j) {
        auto seg = find_path(path.end, j, reuse, exhausted);
        if (!seg) {
          ok = false;
          break;
        }
        for (auto& m : seg->moves) {
          m.tier = j;
          path.moves.push_back(m);
        }
        path.end = std::move(seg->end);
        if (seg->reuse >= 0) {
          path.reuse = seg->reuse;
          break;
        }
      }
      if (!ok && limit_hit_) return std::nullopt;
      if (!ok && (last_tier() > tier || !exhausted)) {
        // The agenda can lead into a state from which a later tier is unreachable: search
        // for the whole goal at once before concluding anything.
        auto seg = find_path(s, last_tier(), reuse, exhausted);
        if (!seg) {
          if (!limit_hit_ && exhausted) dead_.insert(s);
          return std::nullopt;
        }
        path = std::move(*seg);
        for (auto& m : path.moves) m.tier = last_tier();
        ok = true;
      }
      if (!ok) {
        if (!limit_hit_ && exhausted) dead_.insert(s);
        return std::nullopt;
      }
      if (path.reuse >= 0) ++stats_.reused;
      if (opt_.eliminate_redundant) eliminate(s, path);
      auto node = build(s, path, depth);
      if (node || limit_hit_) return node;
      // A branch outcome turned out unsolvable (now in dead_): search again around it.
    }
    return std::nullopt;
  }

  bool path_end_ok(const KnowledgeState& e, int reuse) {
    if (reuse >= 0) return reusable(reuse, e);
    return goal_holds(task_, e, &cache_);
  }

  bool move_ok(const KnowledgeState& s, const Move& m) {
    if (m.action >= 0) return applicable(task_, m.action, s, &cache_);
    return can_branch(s, m.atom);
  }
  KnowledgeState do_move(const KnowledgeState& s, const Move& m) {
    if (m.action >= 0) return apply(task_, m.action, s, &cache_);
    auto n = branch(task_, s, m.atom, m.outcome);
    return n ? std::move(*n) : s;
  }

  // Greedy action elimination (Nakhost & Müller 2010): drop a step, and every later step that
  // becomes inapplicable, whenever the rest still reaches the goal. Only on linear paths.
  void eliminate(const KnowledgeState& s, Path& path) {
    for (const auto& m : path.moves)
      if (m.action < 0) return;
    std::vector<KnowledgeState> st{s};
    for (const auto& m : path.moves) st.push_back(do_move(st.back(), m));
    size_t i = 0;
    while (i < path.moves.size()) {
      if (out_of_limits()) return;
      KnowledgeState cur = st[i];
      std::vector<Move> kept(path.moves.begin(), path.moves.begin() + i);
      for (size_t j = i + 1; j < path.moves.size(); ++j)
        if (move_ok(cur, path.moves[j])) {
          cur = do_move(cur, path.moves[j]);
          kept.push_back(path.moves[j]);
        }
      if (path_end_ok(cur, path.reuse)) {
        path.moves = std::move(kept);
        path.end = cur;
        st.resize(i + 1);
        for (size_t j = i; j < path.moves.size(); ++j)
          st.push_back(do_move(st.back(), path.moves[j]));
      } else {
        ++i;
      }
    }
  }

  std::optional<int> build(const KnowledgeState& s, const Path& path, int depth) {
    std::vector<KnowledgeState> st{s};
    for (const auto& m : path.moves) st.push_back(do_move(st.back(), m));
    int node = path.reuse >= 0 ? path.reuse : goal_node_;
    for (int i = static_cast<int>(path.moves.size()) - 1; i >= 0; --i) {
      const Move& m = path.moves[i];
      if (m.action >= 0) {
        PlanNode n;
        n.kind = PlanNode::Kind::kStep;
        n.action = m.action;
        n.next = node;
        for (const auto& c : task_.actions()[m.action].pre)
          if (c.kind == CondKind::kExternStar)
            n.payloads.push_back(cache_.evaluate(c.id, st[i]).payload);
        auto w = reuse_ok_ ? step_w(m.action, st[i], st[i + 1], node) : std::nullopt;
        node = add_node(std::move(n), std::move(w));
        continue;
      }
      // A branch whose chosen continuation works without the observation is not needed.
      if (reusable(node, st[i])) continue;
      auto other = branch(task_, st[i], m.atom, !m.outcome);
      int other_node = -1;
      if (other) {
        auto o = solve(*other, m.tier, depth + 1);
        if (!o) return std::nullopt;
        other_node = *o;
      }
      PlanNode n;
      n.kind = PlanNode::Kind::kBranch;
      n.atom = m.atom;
      n.if_true = m.outcome ? node : other_node;
      n.if_false = m.outcome ? other_node : node;
      const KnowledgeState* other_state = other ? &*other : nullptr;
      auto w = reuse_ok_ ? branch_w(m.atom, n.if_true, n.if_false, st[i],
                                    m.outcome ? &st[i + 1] : other_state,
                                    m.outcome ? other_state : &st[i + 1])
                         : std::nullopt;
      node = add_node(std::move(n), std::move(w));
    }
    return node;
  }

  // Drops nodes not reachable from the root (left by abandoned attempts), renumbering so
  // that a parent always precedes its children in a depth-first order.
  void compact() {
    const auto& nodes = tree_.nodes();
    std::vector<int> order, id(nodes.size(), -1);
    std::vector<int> stack{tree_.root()};
    while (!stack.empty()) {
      int i = stack.back();
      stack.pop_back();
      if (i < 0 || id[i] >= 0) continue;
      id[i] = static_cast<int>(order.size());
      order.push_back(i);
      const PlanNode& n = nodes[i];
      if (n.kind == PlanNode::Kind::kStep) stack.push_back(n.next);
      if (n.kind == PlanNode::Kind::kBranch) {
        stack.push_back(n.if_false);
        stack.push_back(n.if_true);
      }
    }
    PlanTree out;
    for (int i : order) {
      PlanNode n = nodes[i];
      auto map = [&](int c) { return c < 0 ? -1 : id[c]; };
      n.next = map(n.next);
      n.if_true = map(n.if_true);
      n.if_false = map(n.if_false);
      out.add(std::move(n));
    }
    out.set_root(0);
    tree_ = std::move(out);
  }

  static constexpr int kMaxBranchNesting = 1000;

  const Task& task_;
  const PlannerOptions& opt_;
  ExternCache cache_;
  RelaxedTask relaxed_;
  FFHeuristic ff_;
  Clock::time_point start_time_;
  std::vector<std::vector<int>> tiers_;
  std::vector<Conds> tier_conds_;
  std::vector<std::vector<int>> tier_facts_;
  std::vector<char> relevant_;
  bool reuse_ok_ = false;
  PlanTree tree_;
  std::vector<std::optional<ReuseCond>> w_;
  std::vector<int> comp_of_atom_;                // Kx component of each atom, -1: none
  std::vector<std::vector<AtomId>> comp_atoms_;  // per component
  std::vector<std::vector<int>> comp_sets_;      // per component
  std::vector<int> candidates_;
  int goal_node_ = -1;
  std::unordered_set<KnowledgeState, StateHash> dead_;
  bool limit_hit_ = false;
  std::string limit_reason_;
  long limit_checks_ = 0;
  PlannerStats stats_;
};

}  // namespace

PlanResult plan(const Task& task, ExternOracle& oracle, const PlannerOptions& options) {
  Planner p(task, oracle, options, Clock::now());
  return p.run();
}

}  // namespace kvp::knowledge
