#include "stacking_deadlocks.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>

#include "stacking_event_graph.h"

namespace kvp::bench {
namespace {

// Branch and bound for the smallest set S of blocks that leaves no cycle. With `split`, a block
// in S becomes two events and breaks only the cycles entering it by B or C and leaving it by A
// or C (stacking_deadlocks.h); without, it leaves the graph (a feedback vertex set).
class CycleBreaker {
 public:
  CycleBreaker(int n, std::vector<OnceEdge> edges, bool split, long node_limit)
      : n_(n),
        edges_(std::move(edges)),
        split_(split),
        node_limit_(node_limit),
        in_s_(n, 0),
        forbidden_(n, 0) {}

  // The smallest |S| (or the best found when the node limit stops the search: see complete()).
  int solve() {
    best_ = n_;
    best_set_.assign(n_, 1);  // everything parked (or removed) is always acyclic
    std::vector<int> cand;
    root_bound_ = packing_bound(&cand);
    greedy();
    search(0);
    return best_;
  }
  bool complete() const { return nodes_ <= node_limit_; }
  long nodes() const { return nodes_; }
  int root_bound() const { return root_bound_; }
  const std::vector<char>& best_set() const { return best_set_; }

  // The event ids of the current S: first(x) = x, last(x) = x + n when x is in S, else x.
  int first(int x) const { return x; }
  int last(int x) const { return split_ && in_s_[x] ? x + n_ : x; }
  std::vector<std::vector<std::pair<int, int>>> event_graph() const {
    std::vector<std::vector<std::pair<int, int>>> adj(2 * n_);
    for (size_t i = 0; i < edges_.size(); ++i) {
      const OnceEdge& e = edges_[i];
      if (!split_ && (in_s_[e.u] || in_s_[e.v])) continue;
      const int from = e.kind == OnceEdgeKind::kGoalBelow ? last(e.u) : first(e.u);
      const int to = e.kind == OnceEdgeKind::kAbove ? first(e.v) : last(e.v);
      adj[from].push_back({to, static_cast<int>(i)});
    }
    if (split_)
      for (int x = 0; x < n_; ++x)
        if (in_s_[x]) adj[x].push_back({x + n_, -1});  // kSplit
    return adj;
  }
  void set_s(const std::vector<char>& s) { in_s_ = s; }

 private:
  static constexpr int kInfeasible = std::numeric_limits<int>::max() / 2;

  // The blocks that would break the cycle `path` (edge indices in order, -1 = kSplit) if added.
  std::vector<int> candidates(const std::vector<int>& path) const {
    std::vector<int> out;
    for (size_t i = 0; i < path.size(); ++i) {
      const int in = path[i], outgoing = path[(i + 1) % path.size()];
      if (in < 0 || outgoing < 0) continue;  // through a parked block's two events
      const int x = edges_[in].v;
      if (in_s_[x] || forbidden_[x]) continue;
      if (split_) {
        const bool enters_last = edges_[in].kind != OnceEdgeKind::kAbove;
        const bool leaves_first = edges_[outgoing].kind != OnceEdgeKind::kGoalBelow;
        if (!enters_last || !leaves_first) continue;
      }
      if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // The cycle with the fewest candidates among the shortest cycles through each event, avoiding
  // the blocks in `gone`; false when there is none.
  bool best_cycle(const std::vector<std::vector<std::pair<int, int>>>& adj,
                  const std::vector<char>& gone, std::vector<int>* cand) const {
    bool found = false;
    size_t best_len = 0;
    std::vector<int> parent_edge(2 * n_), parent(2 * n_);
    for (int s = 0; s < 2 * n_; ++s) {
      if (gone[s % n_] || adj[s].empty()) continue;
      std::fill(parent.begin(), parent.end(), -2);
      std::queue<int> q;
      q.push(s);
      parent[s] = -1;
      int closing = -2, closer = -1;
      while (!q.empty() && closing == -2) {
        const int v = q.front();
        q.pop();
        for (const auto& [w, e] : adj[v]) {
          if (gone[w % n_]) continue;
          if (w == s) {
            closing = e;
            closer = v;
            break;
          }
          if (parent[w] == -2) {
            parent[w] = v;
            parent_edge[w] = e;
            q.push(w);
          }
        }
      }
      if (closing == -2) continue;
      std::vector<int> path{closing};
      for (int v = closer; v != s; v = parent[v]) path.push_back(parent_edge[v]);
      std::reverse(path.begin(), path.end());
      std::vector<int> c = candidates(path);
      if (!found || c.size() < cand->size() ||
          (c.size() == cand->size() && path.size() < best_len)) {
        found = true;
        best_len = path.size();
        *cand = std::move(c);
        if (cand->empty()) return true;
      }
    }
    return found;
  }

  // Cycles with disjoint candidate sets, found greedily: each needs its own block in S. The
  // first cycle's candidates go to `branch`. kInfeasible when a cycle has no candidate left.
  int packing_bound(std::vector<int>* branch) const {
    const auto adj = event_graph();
    std::vector<char> gone(n_, 0);
    if (!split_)
      for (int x = 0; x < n_; ++x) gone[x] = in_s_[x];
    int count = 0;
    std::vector<int> cand;
    while (best_cycle(adj, gone, &cand)) {
      if (cand.empty()) return kInfeasible;
      if (count == 0) *branch = cand;
      ++count;
      for (int x : cand) gone[x] = 1;
    }
    return count;
  }

  void record(int size) {
    if (size < best_) {
      best_ = size;
      best_set_ = in_s_;
    }
  }

  // An incumbent: add the first candidate of the chosen cycle until none is left.
  void greedy() {
    std::vector<char> saved = in_s_;
    int size = 0;
    while (true) {
      std::vector<int> cand;
      const int bound = packing_bound(&cand);
      if (bound == kInfeasible) break;
      if (bound == 0) {
        record(size);
        break;
      }
      in_s_[cand.front()] = 1;
      ++size;
    }
    in_s_ = saved;
  }

  void search(int size) {
    if (++nodes_ > node_limit_) return;
    std::vector<int> cand;
    const int bound = packing_bound(&cand);
    if (bound == 0) record(size);
    if (bound == 0 || bound == kInfeasible || size + bound >= best_) return;
    // Branch i takes candidate i and forbids candidates 0..i-1: every S is met once.
    for (size_t i = 0; i < cand.size(); ++i) {
      in_s_[cand[i]] = 1;
      search(size + 1);
      in_s_[cand[i]] = 0;
      forbidden_[cand[i]] = 1;
      if (nodes_ > node_limit_) break;
    }
    for (int x : cand) forbidden_[x] = 0;
  }

  int n_;
  std::vector<OnceEdge> edges_;
  bool split_;
  long node_limit_;
  std::vector<char> in_s_, forbidden_;
  std::vector<char> best_set_;
  int best_ = 0;
  int root_bound_ = 0;
  long nodes_ = 0;
};

// The moves of an acyclic event graph in topological order (smallest event first).
std::vector<BlockMove> schedule(const CycleBreaker& g, int n, const std::vector<char>& parked) {
  const auto adj = g.event_graph();
  std::vector<int> indegree(2 * n, 0);
  std::vector<char> used(2 * n, 0);
  for (int x = 0; x < n; ++x) {
    used[x] = 1;
    if (parked[x]) used[x + n] = 1;
  }
  for (const auto& out : adj)
    for (const auto& [w, e] : out) ++indegree[w];
  std::priority_queue<int, std::vector<int>, std::greater<>> ready;
  for (int v = 0; v < 2 * n; ++v)
    if (used[v] && indegree[v] == 0) ready.push(v);
  std::vector<BlockMove> moves;
  while (!ready.empty()) {
    const int v = ready.top();
    ready.pop();
    const int x = v % n;
    moves.push_back({x, parked[x] && v < n ? 2 : 1});
    for (const auto& [w, e] : adj[v])
      if (--indegree[w] == 0) ready.push(w);
  }
  return moves;  // shorter than n + |S| when a cycle is left: replay_moves rejects it
}

// The complement view, fast when few blocks can move once (random stacks: about 10 of 100): the
// largest set T of once-moved blocks with an acyclic event graph. Parking more blocks never
// makes a cycle, so every subset of a feasible T is feasible, and T is a clique of the graph of
// feasible pairs: a max-clique branch and bound (Tomita's greedy colouring bound), with the
// full acyclicity test on every extension.
class OnceMovedSearch {
 public:
  OnceMovedSearch(int n, std::vector<OnceEdge> edges, long node_limit)
      : n_(n), edges_(std::move(edges)), node_limit_(node_limit), once_(n, 0), pair_(n * n, 0) {}

  // The largest |T| found (the maximum when complete()).
  int solve() {
    std::vector<int> singles;
    for (int x = 0; x < n_; ++x) {
      once_[x] = 1;
      if (events_acyclic(n_, edges_, once_)) singles.push_back(x);
      once_[x] = 0;
    }
    for (size_t i = 0; i < singles.size(); ++i)
      for (size_t j = i + 1; j < singles.size(); ++j) {
        const int a = singles[i], b = singles[j];
        once_[a] = once_[b] = 1;
        pair_[a * n_ + b] = pair_[b * n_ + a] = events_acyclic(n_, edges_, once_);
        once_[a] = once_[b] = 0;
      }
    best_set_.assign(n_, 0);
    root_bound_ = colour_bound(singles, nullptr);
    grow(singles);
    return best_;
  }
  bool complete() const { return nodes_ <= node_limit_; }
  long nodes() const { return nodes_; }
  int root_bound() const { return root_bound_; }                   // an upper bound on |T|
  const std::vector<char>& best_set() const { return best_set_; }  // T

 private:
  // Greedy colouring of `p` in the pair graph: blocks of one colour are pairwise infeasible,
  // so T holds at most one per colour. `order` gets p sorted by colour with the colours.
  int colour_bound(const std::vector<int>& p, std::vector<std::pair<int, int>>* order) const {
    std::vector<std::vector<int>> classes;
    for (int v : p) {
      size_t c = 0;
      for (; c < classes.size(); ++c)
        if (std::none_of(classes[c].begin(), classes[c].end(),
                         [&](int w) { return pair_[v * n_ + w]; }))
          break;
      if (c == classes.size()) classes.emplace_back();
      classes[c].push_back(v);
    }
    if (order)
      for (size_t c = 0; c < classes.size(); ++c)
        for (int v : classes[c]) order->push_back({v, static_cast<int>(c) + 1});
    return static_cast<int>(classes.size());
  }

  void grow(std::vector<int> p) {
    if (++nodes_ > node_limit_) return;
    if (size_ > best_) {
      best_ = size_;
      best_set_ = once_;
    }
    std::vector<std::pair<int, int>> order;
    colour_bound(p, &order);
    while (!order.empty()) {
      const auto [v, colour] = order.back();
      order.pop_back();
      if (size_ + colour <= best_) return;
      once_[v] = 1;
      ++size_;
      std::vector<int> next;
      for (const auto& [w, c] : order) {
        if (!pair_[v * n_ + w]) continue;
        once_[w] = 1;
        if (events_acyclic(n_, edges_, once_)) next.push_back(w);
        once_[w] = 0;
      }
      grow(next);
      once_[v] = 0;
      --size_;
      if (nodes_ > node_limit_) return;
    }
  }

  int n_;
  std::vector<OnceEdge> edges_;
  long node_limit_;
  std::vector<char> once_, pair_, best_set_;
  int size_ = 0, best_ = 0, root_bound_ = 0;
  long nodes_ = 0;
};

}  // namespace

int replay_moves(const StackingInstance& inst, const std::vector<BlockMove>& moves) {
  const SpotLayout l = spot_layout(inst);
  std::vector<int> occupant(l.level.size(), -1), role(l.n, 0);
  for (int b = 0; b < l.n; ++b) occupant[l.start[b]] = b;
  for (const BlockMove& m : moves) {
    if (m.block < 0 || m.block >= l.n || m.role < 0 || m.role > 2 || m.role == role[m.block])
      return -1;
    const int from = l.spot(m.block, role[m.block]), to = l.spot(m.block, m.role);
    if (!move_allowed(l, occupant, m.block, from, to)) return -1;
    occupant[from] = -1;
    occupant[to] = m.block;
    role[m.block] = m.role;
  }
  for (int b = 0; b < l.n; ++b)
    if (role[b] != 1) return -1;
  return static_cast<int>(moves.size());
}

DeadlockOptimum optimum_by_deadlocks(const StackingInstance& inst, long node_limit,
                                     DeadlockMethod method) {
  const SpotLayout l = spot_layout(inst);
  const int n = l.n;
  const std::vector<OnceEdge> edges = once_edges(l);
  DeadlockOptimum out;
  out.complete = out.fvs_complete = true;
  std::vector<char> parked(n, 0);
  int k = 0, k_lower = 0, f = 0;
  for (const auto& members : once_components(n, edges)) {
    const int m = static_cast<int>(members.size());
    // Each search gives a feasible S (upper bound) and a proven lower bound on |S|.
    int upper = m, lower = 0;
    std::vector<char> best(m, 1);
    if (method != DeadlockMethod::kCycles) {
      OnceMovedSearch once(m, restrict_once_edges(edges, members, n), node_limit);
      const int t = once.solve();
      upper = m - t;
      for (int i = 0; i < m; ++i) best[i] = !once.best_set()[i];
      lower = once.complete() ? upper : m - once.root_bound();
      out.nodes += once.nodes();
    }
    if (method == DeadlockMethod::kCycles || (method == DeadlockMethod::kBoth && lower < upper)) {
      CycleBreaker events(m, restrict_once_edges(edges, members, n), true, node_limit);
      const int km = events.solve();
      if (km < upper) {
        upper = km;
        best = events.best_set();
      }
      lower = std::max(lower, events.complete() ? km : events.root_bound());
      out.nodes += events.nodes();
    }
    k += upper;
    k_lower += lower;
    out.complete = out.complete && lower == upper;
    for (int i = 0; i < m; ++i)
      if (best[i]) parked[members[i]] = 1;
    // Only a bound, and a loose one: a smaller budget.
    CycleBreaker fvs(m, restrict_once_edges(edges, members, n), false, std::min(node_limit, 2000L));
    const int fm = fvs.solve();
    f += fvs.complete() ? fm : fvs.root_bound();
    out.fvs_complete = out.fvs_complete && fvs.complete();
    out.nodes += fvs.nodes();
  }
  out.optimum = n + k;
  out.lower = n + k_lower;
  out.fvs_bound = n + f;
  CycleBreaker all(n, edges, true, 0);
  all.set_s(parked);
  for (int x = 0; x < n; ++x)
    if (parked[x]) out.parked.push_back(x);
  out.moves = schedule(all, n, parked);
  return out;
}

}  // namespace kvp::bench
