#include "stacking_event_graph.h"

#include <algorithm>
#include <utility>

namespace kvp::bench {

std::vector<OnceEdge> once_edges(const SpotLayout& l) {
  const int n = l.n;
  std::vector<int> start_occupant(l.level.size(), -1);
  for (int b = 0; b < n; ++b) start_occupant[l.start[b]] = b;
  std::vector<OnceEdge> edges;
  for (int b = 0; b < n; ++b) {
    if (l.goal_below[b] >= 0) edges.push_back({l.goal_below[b], b, OnceEdgeKind::kGoalBelow});
    const int up = l.above[l.start[b]];
    if (up >= 0 && start_occupant[up] >= 0)
      edges.push_back({start_occupant[up], b, OnceEdgeKind::kAbove});
    const int e = start_occupant[l.goal[b]];
    if (e >= 0 && e != b) edges.push_back({e, b, OnceEdgeKind::kGoalSpot});
  }
  return edges;
}

bool events_acyclic(int n, const std::vector<OnceEdge>& edges, const std::vector<char>& once) {
  auto last = [&](int x) { return once[x] ? x : x + n; };
  std::vector<std::vector<int>> adj(2 * n);
  std::vector<int> indegree(2 * n, 0);
  for (const OnceEdge& e : edges) {
    const int from = e.kind == OnceEdgeKind::kGoalBelow ? last(e.u) : e.u;
    const int to = e.kind == OnceEdgeKind::kAbove ? e.v : last(e.v);
    adj[from].push_back(to);
    ++indegree[to];
  }
  int events = 0;
  for (int x = 0; x < n; ++x)
    if (!once[x]) {
      adj[x].push_back(x + n);
      ++indegree[x + n];
    }
  std::vector<int> ready;
  for (int v = 0; v < 2 * n; ++v) {
    if (v < n || !once[v - n]) ++events;
    if ((v < n || !once[v - n]) && indegree[v] == 0) ready.push_back(v);
  }
  int done = 0;
  while (!ready.empty()) {
    const int v = ready.back();
    ready.pop_back();
    ++done;
    for (int w : adj[v])
      if (--indegree[w] == 0) ready.push_back(w);
  }
  return done == events;
}

// Kosaraju.
std::vector<std::vector<int>> once_components(int n, const std::vector<OnceEdge>& edges) {
  std::vector<std::vector<int>> out_adj(n), in_adj(n);
  for (const OnceEdge& e : edges) {
    out_adj[e.u].push_back(e.v);
    in_adj[e.v].push_back(e.u);
  }
  std::vector<int> order;
  std::vector<char> seen(n, 0);
  for (int s = 0; s < n; ++s) {
    if (seen[s]) continue;
    std::vector<std::pair<int, size_t>> stack{{s, 0}};
    seen[s] = 1;
    while (!stack.empty()) {
      auto& [v, i] = stack.back();
      if (i < out_adj[v].size()) {
        const int w = out_adj[v][i++];
        if (!seen[w]) {
          seen[w] = 1;
          stack.push_back({w, 0});
        }
      } else {
        order.push_back(v);
        stack.pop_back();
      }
    }
  }
  std::vector<int> comp(n, -1);
  std::vector<std::vector<int>> out;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (comp[*it] >= 0) continue;
    std::vector<int> members, todo{*it};
    comp[*it] = static_cast<int>(out.size());
    while (!todo.empty()) {
      const int v = todo.back();
      todo.pop_back();
      members.push_back(v);
      for (int w : in_adj[v])
        if (comp[w] < 0) {
          comp[w] = comp[*it];
          todo.push_back(w);
        }
    }
    std::sort(members.begin(), members.end());
    out.push_back(members);
  }
  std::erase_if(out, [](const auto& c) { return c.size() < 2; });
  return out;
}

std::vector<OnceEdge> restrict_once_edges(const std::vector<OnceEdge>& edges,
                                          const std::vector<int>& members, int n) {
  std::vector<int> index(n, -1);
  for (size_t i = 0; i < members.size(); ++i) index[members[i]] = static_cast<int>(i);
  std::vector<OnceEdge> out;
  for (const OnceEdge& e : edges)
    if (index[e.u] >= 0 && index[e.v] >= 0) out.push_back({index[e.u], index[e.v], e.kind});
  return out;
}

}  // namespace kvp::bench
