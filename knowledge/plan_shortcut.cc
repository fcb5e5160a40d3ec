#include "knowledge/plan_shortcut.h"

#include <algorithm>
#include <unordered_map>

namespace kvp::knowledge {

namespace {

// Bounds one search when the window's actions commute a lot (window! orders at most).
constexpr size_t kMaxNodes = 4096;

struct Node {
  KnowledgeState state;
  int parent = -1;
  ActionId action = -1;
  int depth = 0;
};

struct Found {
  int end = -1;   // the stretch [i, end) is replaced
  int node = -1;  // by the path to this search node
  int saving = 0;
};

// The best shortcut of a stretch starting at i, over the actions of [i, hi).
Found search(const Task& task, const std::vector<KnowledgeState>& st,
             const std::vector<ActionId>& actions, size_t i, size_t hi, ExternEvaluator* ext,
             const StepFunction& step, std::vector<Node>& nodes, ShortcutStats& stats) {
  std::unordered_map<KnowledgeState, int, StateHash> target;  // state -> the latest j
  for (size_t j = i + 1; j <= hi; ++j) target[st[j]] = static_cast<int>(j);
  std::vector<ActionId> cand;
  for (size_t k = i; k < hi; ++k)
    if (std::find(cand.begin(), cand.end(), actions[k]) == cand.end()) cand.push_back(actions[k]);
  const int max_depth = static_cast<int>(hi - i) - 1;
  nodes.clear();
  nodes.push_back({st[i], -1, -1, 0});
  std::unordered_map<KnowledgeState, int, StateHash> seen{{st[i], 0}};
  Found best;
  for (size_t q = 0; q < nodes.size(); ++q) {
    const int d = nodes[q].depth;
    if (auto t = target.find(nodes[q].state); t != target.end()) {
      const int saving = t->second - static_cast<int>(i) - d;
      if (saving > best.saving) best = {t->second, static_cast<int>(q), saving};
    }
    // Deeper nodes can only save less than the best found so far.
    if (d >= max_depth || max_depth - d <= best.saving || nodes.size() >= kMaxNodes) continue;
    for (ActionId a : cand) {
      if (!applicable(task, a, nodes[q].state, ext)) continue;
      ++stats.applications;
      KnowledgeState next = step(a, nodes[q].state);
      if (seen.count(next)) continue;
      seen.emplace(next, static_cast<int>(nodes.size()));
      nodes.push_back({std::move(next), static_cast<int>(q), a, d + 1});
    }
  }
  return best;
}

}  // namespace

std::vector<ActionId> shortcut_windows(const Task& task, const KnowledgeState& start,
                                       std::vector<ActionId> actions, ExternEvaluator* ext,
                                       int window, const std::function<bool()>& stop,
                                       ShortcutStats* stats, const StepFunction& step_fn) {
  ShortcutStats local;
  ShortcutStats& s = stats ? *stats : local;
  if (window < 2) return actions;
  const StepFunction step = step_fn ? step_fn : [&](ActionId a, const KnowledgeState& from) {
    return apply(task, a, from, ext);
  };
  std::vector<KnowledgeState> st{start};
  for (ActionId a : actions) st.push_back(step(a, st.back()));
  std::vector<Node> nodes;
  size_t i = 0;
  while (i < actions.size()) {
    if (stop && stop()) break;
    const size_t hi = std::min(actions.size(), i + static_cast<size_t>(window));
    Found f = search(task, st, actions, i, hi, ext, step, nodes, s);
    if (f.saving <= 0) {
      ++i;
      continue;
    }
    std::vector<ActionId> repl;
    for (int q = f.node; nodes[q].parent >= 0; q = nodes[q].parent) repl.push_back(nodes[q].action);
    std::reverse(repl.begin(), repl.end());
    actions.erase(actions.begin() + static_cast<long>(i), actions.begin() + f.end);
    actions.insert(actions.begin() + static_cast<long>(i), repl.begin(), repl.end());
    st.resize(i + 1);
    for (size_t k = i; k < actions.size(); ++k) st.push_back(step(actions[k], st.back()));
    ++s.shortcuts;
    s.steps_saved += f.saving;
  }
  return actions;
}

}  // namespace kvp::knowledge
