// msg::remaining_depth (idl/msg/plan_depth.h) on seeded random plans (parent-before-child
// DAGs with shared children, branches and goals), against a direct recursion.

#include "idl/msg/plan_depth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace kvp;

namespace {

int longest(const msg::Plan& p, size_t i) {
  int best = 0;
  for (const auto& e : p.nodes[i].edges) best = std::max(best, longest(p, e.child));
  return best + (p.nodes[i].kind == msg::NodeKind::kAction ? 1 : 0);
}

TEST(PlanDepth, IsTheLongestRunOfActionsToALeaf) {
  std::mt19937 rng(31);
  for (int round = 0; round < 300; ++round) {
    msg::Plan p;
    const size_t n = 1 + rng() % 25;
    for (size_t i = 0; i < n; ++i) {
      msg::PlanNode node;
      node.step_id = static_cast<uint32_t>(i);
      node.kind = i + 1 == n || rng() % 6 == 0 ? msg::NodeKind::kGoal
                  : rng() % 4 == 0             ? msg::NodeKind::kBranch
                                               : msg::NodeKind::kAction;
      if (node.kind != msg::NodeKind::kGoal) {
        const size_t fan = node.kind == msg::NodeKind::kBranch ? 2 : 1;
        for (size_t k = 0; k < fan; ++k) {
          node.edges.push_back({{}, static_cast<uint32_t>(i + 1 + rng() % (n - i - 1))});
        }
      }
      p.nodes.push_back(node);
    }
    for (size_t i = 0; i < n; ++i) EXPECT_EQ(msg::remaining_depth(p, i), longest(p, i)) << i;
    EXPECT_EQ(msg::remaining_depth(p, n), 0);
  }
}

}  // namespace
