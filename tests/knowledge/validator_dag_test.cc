// The validator walks plans as DAGs (memoised per projected knowledge state): it must agree with
// a naive walk of the unfolded tree on every plan, valid or broken, and scale with the stored
// size on FORCE SENSING.
#include <random>

#include "knowledge/semantics.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

using testing::compile_deploy;

// Reference: every root-to-leaf path of the unfolded tree, no sharing. Returns the number of
// goal leaves, or -1 when some path fails (or exceeds `budget` nodes: cycles).
long unfolded_leaves(const Task& task, const PlanTree& plan, int node, const KnowledgeState& s,
                     ExternCache& cache, long& budget) {
  const auto& nodes = plan.nodes();
  if (node < 0 || node >= static_cast<int>(nodes.size()) || --budget < 0) return -1;
  const PlanNode& n = nodes[node];
  switch (n.kind) {
    case PlanNode::Kind::kGoal:
      return goal_holds(task, s, &cache) ? 1 : -1;
    case PlanNode::Kind::kStep:
      if (n.action < 0 || !applicable(task, n.action, s, &cache)) return -1;
      return unfolded_leaves(task, plan, n.next, apply(task, n.action, s, &cache), cache, budget);
    case PlanNode::Kind::kBranch: {
      Truth t = s.kf(n.atom);
      if (t == Truth::kUnknown && !s.kw(n.atom)) return -1;
      long leaves = 0;
      bool any = false;
      for (bool value : {true, false}) {
        if (t != Truth::kUnknown && (t == Truth::kTrue) != value) continue;
        auto child = t == Truth::kUnknown ? branch(task, s, n.atom, value) : s;
        if (!child) continue;
        long sub =
            unfolded_leaves(task, plan, value ? n.if_true : n.if_false, *child, cache, budget);
        if (sub < 0) return -1;
        leaves += sub;
        any = true;
      }
      return any ? leaves : -1;
    }
  }
  return -1;
}

TEST(ValidatorDag, ForceSensing20InProportionToTheStoredPlan) {
  auto c = compile_deploy("force_sensing.kvp", "problems/force-20.kvp");
  SymbolicOracle oracle(c.oracle);
  PlanResult r = plan(c.task, oracle);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  SymbolicOracle check(c.oracle);
  ValidationResult v = validate(c.task, r.plan, check);
  ASSERT_TRUE(v.ok) << v.message;
  EXPECT_EQ(v.paths, 1L << 20);
  // Once per stored node and distinct projection: a small multiple of the stored size, not of
  // the 2^20 paths.
  EXPECT_LE(v.steps, 4 * static_cast<long>(r.plan.nodes().size())) << v.steps;
}

// Seeded random corruptions of FORCE SENSING plans (actions replaced, children redirected,
// branch atoms changed): the DAG walk and the unfolded walk must give the same verdict and, for
// valid plans, the same number of leaves.
TEST(ValidatorDag, AgreesWithTheUnfoldedTreeOnRandomCorruptions) {
  std::mt19937 rng(20261216);
  int broken = 0, still_valid = 0;
  for (int n : {2, 3, 5, 7}) {
    auto c = compile_deploy("force_sensing.kvp", fmt::format("problems/force-{:02d}.kvp", n));
    SymbolicOracle oracle(c.oracle);
    PlanResult r = plan(c.task, oracle);
    ASSERT_EQ(r.status, PlanStatus::kSolved);
    const int num_actions = static_cast<int>(c.task.actions().size());
    for (int trial = 0; trial < 150; ++trial) {
      PlanTree p = r.plan;
      auto& nodes = p.mutable_nodes();
      const int num_nodes = static_cast<int>(nodes.size());
      int edits = 1 + static_cast<int>(rng() % 2);
      for (int e = 0; e < edits; ++e) {
        PlanNode& x = nodes[rng() % num_nodes];
        switch (rng() % 4) {
          case 0:
            if (x.kind == PlanNode::Kind::kStep) x.action = static_cast<int>(rng() % num_actions);
            break;
          case 1:
            if (x.kind == PlanNode::Kind::kStep)
              x.next = static_cast<int>(rng() % num_nodes);
            else if (x.kind == PlanNode::Kind::kBranch)
              (rng() % 2 ? x.if_true : x.if_false) = static_cast<int>(rng() % num_nodes);
            break;
          case 2:
            if (x.kind == PlanNode::Kind::kBranch)
              x.atom = static_cast<int>(rng() % c.task.num_atoms());
            break;
          default:
            if (x.kind == PlanNode::Kind::kBranch) std::swap(x.if_true, x.if_false);
            break;
        }
      }
      SymbolicOracle o1(c.oracle), o2(c.oracle);
      ValidationResult v = validate(c.task, p, o1);
      ExternCache cache(c.task, o2);
      long budget = 20000;  // also bounds the recursion depth (cycles)
      long ref = unfolded_leaves(c.task, p, p.root(), c.task.initial_state(), cache, budget);
      ASSERT_EQ(v.ok, ref >= 0) << "n=" << n << " trial " << trial << ": " << v.message << "\n"
                                << to_text(c.task, p);
      if (v.ok) {
        EXPECT_EQ(v.paths, ref);
        ++still_valid;
      } else {
        ++broken;
      }
    }
  }
  // The corruptions must exercise both verdicts.
  EXPECT_GT(broken, 100);
  EXPECT_GT(still_valid, 10);
}

}  // namespace
}  // namespace kvp::knowledge
