#include "client/web/progress.h"

#include <algorithm>

#include "idl/msg/names.h"
#include "idl/msg/plan_depth.h"

namespace kvp::client::web {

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
      const int left =
          msg::remaining_depth(*plan, i) - (last->state == msg::NodeState::kDone ? 1 : 0);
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
