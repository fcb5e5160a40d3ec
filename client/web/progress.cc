#include "client/web/progress.h"

#include <algorithm>
#include <vector>

#include "idl/msg/names.h"

namespace kvp::client::web {

namespace {

// Action steps on the longest way from `node` to a leaf, `node` included (as the engine
// counts what is left). Nodes are indexed parent before child (idl/README.md, "Plans").
int remaining_depth(const msg::Plan& plan, size_t node) {
  std::vector<int> depth(plan.nodes.size(), 0);
  for (size_t i = plan.nodes.size(); i-- > node;) {
    const auto& n = plan.nodes[i];
    int best = 0;
    for (const auto& e : n.edges) {
      if (e.child > i && e.child < plan.nodes.size()) best = std::max(best, depth[e.child]);
    }
    depth[i] = best + (n.kind == msg::NodeKind::kAction ? 1 : 0);
  }
  return depth[node];
}

}  // namespace

float implied_progress(const msg::ExecutionStatus& s, const msg::Plan* plan) {
  if (s.progress > 0 || !msg::is_terminal(s.state)) return s.progress;
  if (s.state == msg::RequestState::kSucceeded) return 1.0f;
  int done = 0;
  const msg::ExecutedStep* last = nullptr;  // where it stopped, on the status's revision
  for (const auto& e : s.executed) {
    done += e.state == msg::NodeState::kDone;
    if (e.revision == s.revision) last = &e;
  }
  if (plan && last) {
    for (size_t i = 0; i < plan->nodes.size(); ++i) {
      if (plan->nodes[i].step_id != last->step_id) continue;
      // A done last step is no longer left; a failed or interrupted one is.
      const int left = remaining_depth(*plan, i) - (last->state == msg::NodeState::kDone ? 1 : 0);
      const int total = done + std::max(0, left);
      return total > 0 ? static_cast<float>(done) / static_cast<float>(total) : 0.0f;
    }
  }
  if (!s.nodes.empty()) {
    const auto n = std::count_if(s.nodes.begin(), s.nodes.end(),
                                 [](const auto& x) { return x.state == msg::NodeState::kDone; });
    return static_cast<float>(n) / static_cast<float>(s.nodes.size());
  }
  return 0.0f;
}

}  // namespace kvp::client::web
