// Plan trees: printed forms, and the validator on good and broken plans.
#include <gtest/gtest.h>

#include "test_util.h"

namespace kvp::knowledge {
namespace {

using testing::compile_deploy;
using testing::plan_and_validate;

TEST(PlanTree, DotHasThePoPrpForm) {
  auto c = compile_deploy("force_sensing.kvp", "problems/force-02.kvp");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  std::string dot = to_dot(c.task, r.plan);
  EXPECT_EQ(dot.rfind("digraph plan {", 0), 0u);
  EXPECT_NE(dot.find("[label=\"Goal!\" peripheries=2]"), std::string::npos);
  EXPECT_NE(dot.find("[label=\"isSpillable(c1)\" shape=box]"), std::string::npos);
  EXPECT_NE(dot.find("[label=\"true\"]"), std::string::npos);
  EXPECT_NE(dot.find("[label=\"lift(c1, source)\"]"), std::string::npos);
}

TEST(PlanTree, TextListsEveryNode) {
  auto c = compile_deploy("force_sensing.kvp", "problems/force-01.kvp");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  std::string text = to_text(c.task, r.plan);
  EXPECT_NE(text.find("branch on isSpillable(c1)"), std::string::npos);
  EXPECT_NE(text.find("if true:"), std::string::npos);
  EXPECT_NE(text.find("if false:"), std::string::npos);
  EXPECT_EQ(json_quote("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
}

TEST(Validator, ReportsTheFirstFailingStep) {
  auto c = compile_deploy("mobile_manipulation.kvp", "problems/stacking-02.kvp");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  SymbolicOracle oracle(c.oracle);
  // Drop the first perceive: the following pickUp lacks K(knownPosition(...)).
  PlanTree broken = r.plan;
  auto& nodes = broken.mutable_nodes();
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].kind == PlanNode::Kind::kStep &&
        c.task.actions()[nodes[i].action].name == "perceive") {
      for (auto& n : nodes)
        if (n.next == static_cast<int>(i)) n.next = nodes[i].next;
      if (broken.root() == static_cast<int>(i)) broken.set_root(nodes[i].next);
      break;
    }
  }
  ValidationResult v = validate(c.task, broken, oracle);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.message.find("pickUp"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("K(knownPosition("), std::string::npos) << v.message;
}

TEST(Validator, ChecksEveryBranchAndTheGoal) {
  auto c = compile_deploy("force_sensing.kvp", "problems/force-01.kvp");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  SymbolicOracle oracle(c.oracle);
  ValidationResult ok = validate(c.task, r.plan, oracle);
  EXPECT_TRUE(ok.ok);
  EXPECT_EQ(ok.paths, 2);
  // Cut the "false" outcome: the validator must notice the missing branch.
  PlanTree cut = r.plan;
  for (auto& n : cut.mutable_nodes())
    if (n.kind == PlanNode::Kind::kBranch) n.if_false = -1;
  ValidationResult v = validate(c.task, cut, oracle);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.message.find("no plan for outcome false"), std::string::npos) << v.message;
  // A plan that stops early fails at its goal leaf.
  PlanTree early;
  early.set_root(early.add(PlanNode{}));
  ValidationResult g = validate(c.task, early, oracle);
  EXPECT_FALSE(g.ok);
  EXPECT_NE(g.message.find("goal leaf after 0 steps"), std::string::npos) << g.message;
}

TEST(Validator, RejectsABranchWithoutSensing) {
  auto c = compile_deploy("force_sensing.kvp", "problems/force-01.kvp");
  SymbolicOracle oracle(c.oracle);
  PlanTree p;
  int goal = p.add(PlanNode{});
  PlanNode b;
  b.kind = PlanNode::Kind::kBranch;
  for (AtomId a = 0; a < c.task.num_atoms(); ++a)
    if (c.task.atom_name(a) == "isSpillable(c1)") b.atom = a;
  ASSERT_GE(b.atom, 0);
  b.if_true = goal;
  b.if_false = goal;
  p.set_root(p.add(b));
  ValidationResult v = validate(c.task, p, oracle);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.message.find("Kw("), std::string::npos) << v.message;
}

}  // namespace
}  // namespace kvp::knowledge
