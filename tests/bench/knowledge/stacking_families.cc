#include "stacking_families.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <tuple>
#include <unordered_map>

namespace kvp::bench {
namespace {

std::vector<int> iota(int a, int b) {  // a..b-1
  std::vector<int> v;
  for (int i = a; i < b; ++i) v.push_back(i);
  return v;
}

Stacks random_stacks(int n, int positions, std::mt19937_64& rng) {
  std::vector<int> order = iota(0, n);
  std::shuffle(order.begin(), order.end(), rng);
  Stacks s;
  for (int p = 0; p < positions; ++p) s.push_back({fmt::format("P{}", p), {}});
  for (int b : order) s[rng() % positions].second.push_back(b);
  std::erase_if(s, [](const auto& x) { return x.second.empty(); });
  return s;
}

}  // namespace

SpotLayout spot_layout(const StackingInstance& inst) {
  SpotLayout l;
  l.n = inst.n;
  std::map<std::pair<std::string, int>, int> ids;
  auto spot = [&](const std::string& pos, int level) {
    auto [it, fresh] = ids.try_emplace({pos, level}, static_cast<int>(ids.size()));
    return it->second;
  };
  l.start.assign(inst.n, -1);
  l.goal.assign(inst.n, -1);
  l.park.assign(inst.n, -1);
  l.goal_below.assign(inst.n, -1);
  for (const auto& [pos, bs] : inst.init)
    for (size_t k = 0; k < bs.size(); ++k) l.start[bs[k]] = spot(pos, static_cast<int>(k));
  for (const auto& [pos, bs] : inst.goal)
    for (size_t k = 0; k < bs.size(); ++k) {
      l.goal[bs[k]] = spot(pos, static_cast<int>(k));
      if (k > 0) l.goal_below[bs[k]] = bs[k - 1];
    }
  for (int b = 0; b < inst.n; ++b) l.park[b] = spot(fmt::format("park_{}", b), 0);
  const int ns = static_cast<int>(ids.size());
  l.above.assign(ns, -1);
  l.below.assign(ns, -1);
  l.level.assign(ns, 0);
  for (const auto& [key, id] : ids) {
    l.level[id] = key.second;
    auto up = ids.find({key.first, key.second + 1});
    if (up != ids.end()) {
      l.above[id] = up->second;
      l.below[up->second] = id;
    }
  }
  return l;
}

bool move_allowed(const SpotLayout& l, const std::vector<int>& occupant, int b, int from, int to) {
  if (l.above[from] >= 0 && occupant[l.above[from]] >= 0) return false;  // not clear
  if (occupant[to] >= 0 && occupant[to] != b) return false;              // spot taken
  if (l.level[to] == 0) return true;
  const int s = l.below[to];
  return s >= 0 && occupant[s] >= 0 && occupant[s] != b;  // supported by another block
}

StackingInstance make_family(const std::string& family, int n, uint64_t seed) {
  StackingInstance s;
  s.family = family;
  s.n = n;
  if (family == "seed") {
    s.init = {{"T1", {0}}};
    if (n > 1) s.init.push_back({"P0", iota(1, n)});
    s.goal = {{"P0", iota(0, n)}};
    // b2..bn start on top of b1's goal spot and belong above b1: each must leave before b1
    // arrives and arrive after it, so each moves twice; b1 once.
    s.known_optimum = 2 * n - 1;
  } else if (family == "reverse") {
    std::vector<int> r = iota(0, n);
    std::reverse(r.begin(), r.end());
    s.init = {{"P0", iota(0, n)}};
    s.goal = {{"P0", r}};
    // When bk first moves, b1..bk-1 are still below it and b1 holds level 0, under every goal
    // spot: no block's first move reaches its goal (n >= 2), so each moves twice.
    s.known_optimum = n == 1 ? 1 : 2 * n;
  } else if (family == "transfer") {
    s.init = {{"P0", iota(0, n)}};
    s.goal = {{"P1", iota(0, n)}};
    // bk (k >= 2) first moves while bk-1, its goal support, is still in the old stack.
    s.known_optimum = 2 * n - 1;
  } else if (family == "transfer-reversed") {
    std::vector<int> r = iota(0, n);
    std::reverse(r.begin(), r.end());
    s.init = {{"P0", iota(0, n)}};
    s.goal = {{"P1", r}};
    s.known_optimum = n;  // each block once, straight to its goal: the lower bound n
  } else {
    std::mt19937_64 rng(seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(n));
    s.family = "random";
    s.init = random_stacks(n, 3, rng);
    s.goal = random_stacks(n, 3, rng);
  }
  return s;
}

std::string problem_text(const StackingInstance& inst, const std::vector<std::string>& names_in,
                         uint64_t shuffle_seed) {
  const int n = inst.n;
  std::vector<std::string> names = names_in;
  if (names.empty())
    for (int i = 0; i < n; ++i) names.push_back(fmt::format("b{}", i + 1));
  struct Loc {
    std::string name, pos;
    int level;
    int owner;
  };
  std::vector<Loc> locs;
  std::vector<std::string> start(n), target(n);
  for (const auto& [role, stacks, out] :
       {std::tuple{"s", &inst.init, &start}, std::tuple{"g", &inst.goal, &target}})
    for (const auto& [pos, bs] : *stacks)
      for (size_t k = 0; k < bs.size(); ++k) {
        std::string name = fmt::format("{}_{}", role, names[bs[k]]);
        locs.push_back({name, pos, static_cast<int>(k), bs[k]});
        (*out)[bs[k]] = name;
      }
  for (int b = 0; b < n; ++b) locs.push_back({"p_" + names[b], "park_" + names[b], 0, b});
  std::sort(locs.begin(), locs.end(), [](const Loc& a, const Loc& b) { return a.name < b.name; });
  std::vector<std::string> objects = names, init, goal;
  init.push_back("K(handEmpty)");
  init.push_back("K(isCloseTo = home)");
  for (int b = 0; b < n; ++b)
    init.push_back(fmt::format("K(getObjectLocation({}) = {})", names[b], start[b]));
  for (const auto& l : locs)
    init.push_back(fmt::format("K(requestedSpaceFor({}) = {})", l.name, names[l.owner]));
  for (const auto& l : locs) {
    if (l.level == 0) init.push_back(fmt::format("K(onTable({}))", l.name));
    for (const auto& o : locs) {
      if (o.name != l.name && o.pos == l.pos && o.level == l.level)
        init.push_back(fmt::format("K(overlaps({}, {}))", l.name, o.name));
      if (o.pos == l.pos && o.level == l.level - 1 && o.owner != l.owner)
        init.push_back(fmt::format("K(restsOn({}, {}))", l.name, o.name));
    }
  }
  for (int b = 0; b < n; ++b)
    goal.push_back(fmt::format("K(getObjectLocation({}) = {})", names[b], target[b]));
  goal.push_back("K(handEmpty)");
  std::vector<std::string> loc_names{"home"};
  for (const auto& l : locs) loc_names.push_back(l.name);
  if (shuffle_seed != 0) {
    std::mt19937_64 rng(shuffle_seed);
    std::shuffle(objects.begin(), objects.end(), rng);
    std::shuffle(loc_names.begin(), loc_names.end(), rng);
    std::shuffle(init.begin(), init.end(), rng);
    std::shuffle(goal.begin(), goal.end(), rng);
  }
  std::string out =
      fmt::format("# {} stacking, {} blocks (tests/bench/knowledge)\n", inst.family, n);
  out += fmt::format("problem {}_{} for mobile_manipulation\n\nobjects:\n ",
                     inst.family == "transfer-reversed" ? "transfer_reversed" : inst.family, n);
  for (const auto& o : objects) out += " " + o;
  out += " : object\n ";
  for (const auto& l : loc_names) out += " " + l;
  out += " : location\n\ninit:\n";
  for (const auto& i : init) out += "  " + i + "\n";
  out += "\ngoal:\n  ";
  for (size_t i = 0; i < goal.size(); ++i) out += (i ? " &\n  " : "") + goal[i];
  return out + "\n";
}

int optimum_exact(const StackingInstance& inst, int max_n) {
  if (inst.n > max_n) return -1;
  const SpotLayout l = spot_layout(inst);
  const int n = l.n;
  auto spot_of = [&](int b, int role) { return l.spot(b, role); };
  std::vector<uint64_t> pow3(n + 1, 1);
  for (int i = 1; i <= n; ++i) pow3[i] = pow3[i - 1] * 3;
  const uint64_t goal_code = [&] {
    uint64_t c = 0;
    for (int b = 0; b < n; ++b) c += pow3[b] * 1;
    return c;
  }();
  std::unordered_map<uint64_t, int> dist{{0, 0}};
  std::queue<uint64_t> q;
  q.push(0);
  std::vector<int> occ(l.level.size(), -1), role(n);
  while (!q.empty()) {
    uint64_t c = q.front();
    q.pop();
    int d = dist[c];
    if (c == goal_code) return d;
    std::fill(occ.begin(), occ.end(), -1);
    for (int b = 0; b < n; ++b) {
      role[b] = static_cast<int>((c / pow3[b]) % 3);
      occ[spot_of(b, role[b])] = b;
    }
    for (int b = 0; b < n; ++b) {
      int here = spot_of(b, role[b]);
      for (int r = 0; r < 3; ++r) {
        if (r == role[b] || !move_allowed(l, occ, b, here, spot_of(b, r))) continue;
        uint64_t next = c + (static_cast<uint64_t>(r) - role[b]) * pow3[b];
        if (dist.emplace(next, d + 1).second) q.push(next);
      }
    }
  }
  return -1;
}

int lower_bound(const StackingInstance& inst) {
  const SpotLayout l = spot_layout(inst);
  const int n = l.n;
  std::vector<std::set<int>> succ(n);  // edge b -> c: b's single move precedes c's
  std::vector<int> start_occupant(l.level.size(), -1);
  for (int b = 0; b < n; ++b) start_occupant[l.start[b]] = b;
  for (int b = 0; b < n; ++b) {
    if (l.goal_below[b] >= 0) succ[l.goal_below[b]].insert(b);  // support placed first
    int up = l.above[l.start[b]];
    if (up >= 0 && start_occupant[up] >= 0) succ[start_occupant[up]].insert(b);  // above leaves
    int e = start_occupant[l.goal[b]];
    if (e >= 0 && e != b) succ[e].insert(b);  // the block on b's goal spot leaves first
  }
  std::vector<char> alive(n, 1);
  int cycles = 0;
  while (true) {
    // Shortest cycle among live vertices (BFS from each vertex back to itself).
    std::vector<int> best;
    for (int s = 0; s < n; ++s) {
      if (!alive[s]) continue;
      std::vector<int> parent(n, -2);
      std::queue<int> q;
      q.push(s);
      parent[s] = -1;
      bool found = false;
      int last = -1;
      while (!q.empty() && !found) {
        int v = q.front();
        q.pop();
        for (int w : succ[v]) {
          if (!alive[w]) continue;
          if (w == s) {
            found = true;
            last = v;
            break;
          }
          if (parent[w] == -2) {
            parent[w] = v;
            q.push(w);
          }
        }
      }
      if (!found) continue;
      std::vector<int> cyc;
      for (int v = last; v != -1; v = parent[v]) cyc.push_back(v);
      if (best.empty() || cyc.size() < best.size()) best = cyc;
    }
    if (best.empty()) break;
    ++cycles;
    for (int v : best) alive[v] = 0;
  }
  return n + cycles;
}

}  // namespace kvp::bench
