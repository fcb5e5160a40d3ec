#include "idl/msg/plan_depth.h"

#include <algorithm>
#include <vector>

namespace kvp::msg {

int remaining_depth(const Plan& plan, size_t node) {
  if (node >= plan.nodes.size()) return 0;
  std::vector<int> depth(plan.nodes.size(), 0);
  for (size_t i = plan.nodes.size(); i-- > node;) {
    const auto& n = plan.nodes[i];
    int best = 0;
    for (const auto& e : n.edges) {
      if (e.child > i && e.child < plan.nodes.size()) best = std::max(best, depth[e.child]);
    }
    depth[i] = best + (n.kind == NodeKind::kAction ? 1 : 0);
  }
  return depth[node];
}

}  // namespace kvp::msg
