// Reading plans printed as DOT in the PO-PRP / CPOR form.
#include <gtest/gtest.h>

#include <string>

#include "knowledge/pddl/dot_reader.h"

namespace kvp::pddl {
namespace {

TEST(DotReaderTest, ReadsActionsObservationsAndGoalLeaves) {
  const std::string dot = R"dot(digraph G {
  node [fontname="Helvetica"];
  0 [label="SENSE-DOOR LEFT", shape=box];
  1 [label="go-through(left,right)"];
  2 [label = "(go-around left right)"];
  3 [label = "Goal!", peripheries = 2];
  4 [label = "Goal!" peripheries = 2];
  0->1 [label = "T"];
  0 -> 2 [label="F"];
  1 -> 3; 2->4;
})dot";
  auto plan = read_dot_plan(dot, "p.dot");
  ASSERT_TRUE(plan.has_value()) << plan.error().to_string();
  ASSERT_EQ(plan->nodes.size(), 5u);
  const PlanNode& root = plan->nodes[static_cast<std::size_t>(plan->root)];
  EXPECT_EQ(root.kind, PlanNode::Kind::kObserve);
  EXPECT_EQ(root.label(), "(sense-door left)");
  const PlanNode& t = plan->nodes[static_cast<std::size_t>(root.if_true)];
  const PlanNode& f = plan->nodes[static_cast<std::size_t>(root.if_false)];
  EXPECT_EQ(t.label(), "(go-through left right)");
  EXPECT_EQ(f.label(), "(go-around left right)");
  EXPECT_EQ(plan->nodes[static_cast<std::size_t>(t.next)].kind, PlanNode::Kind::kGoal);
  EXPECT_EQ(plan->nodes[static_cast<std::size_t>(f.next)].kind, PlanNode::Kind::kGoal);
}

TEST(DotReaderTest, NegatedEdgeLabelIsTheFalseBranchAndChainsWork) {
  const std::string dot =
      "digraph { a [label=\"sense x\" shape=box]; b [label=\"do x\"]; c [label=\"undo x\"];\n"
      "  g [label=\"Goal!\" peripheries=2];\n"
      "  a -> b [label=\"(p x)\"]; a -> c [label=\"not (p x)\"]; b -> g -> h; c -> g }";
  auto plan = read_dot_plan(dot, "p.dot");
  ASSERT_FALSE(plan.has_value());  // the chain g -> h gives the goal leaf an out-edge
  EXPECT_NE(plan.error().message.find("goal node 'g' has an out-edge"), std::string::npos);
  std::string fixed = dot;
  fixed.replace(fixed.find("b -> g -> h"), 11, "b -> g");
  auto ok = read_dot_plan(fixed, "p.dot");
  ASSERT_TRUE(ok.has_value()) << ok.error().to_string();
  const PlanNode& root = ok->nodes[static_cast<std::size_t>(ok->root)];
  EXPECT_EQ(ok->nodes[static_cast<std::size_t>(root.if_true)].action, "do");
  EXPECT_EQ(ok->nodes[static_cast<std::size_t>(root.if_false)].action, "undo");
}

TEST(DotReaderTest, RoundTripsItsOwnOutput) {
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  const int a = plan.add_action("a", {"x"}, goal);
  const int b = plan.add_action("b", {}, goal);
  plan.root = plan.add_observe("s", {"x", "y"}, a, b);
  auto back = read_dot_plan(plan.to_dot(), "p.dot");
  ASSERT_TRUE(back.has_value()) << back.error().to_string();
  EXPECT_EQ(back->to_dot(), plan.to_dot());
}

TEST(DotReaderTest, ErrorsAreLocated) {
  auto branching_action = read_dot_plan("digraph {\n a -> b;\n a -> c;\n}", "x.dot");
  ASSERT_FALSE(branching_action.has_value());
  EXPECT_EQ(branching_action.error().where.line, 3);
  EXPECT_EQ(branching_action.error().where.column, 2);
  EXPECT_NE(branching_action.error().message.find("more than one out-edge"), std::string::npos);

  auto two_roots = read_dot_plan("digraph { a; b; }", "x.dot");
  ASSERT_FALSE(two_roots.has_value());
  EXPECT_NE(two_roots.error().message.find("several nodes without in-edges"), std::string::npos);

  auto unlabeled = read_dot_plan("digraph { s [shape=box]; s -> t; }", "x.dot");
  ASSERT_FALSE(unlabeled.has_value());
  EXPECT_NE(unlabeled.error().message.find("no label"), std::string::npos);

  auto unterminated = read_dot_plan("digraph { a [label=\"oops] }", "x.dot");
  ASSERT_FALSE(unterminated.has_value());
  EXPECT_EQ(unterminated.error().to_string(), "x.dot:1:20: error: unterminated string");

  auto not_dot = read_dot_plan("(define (domain d))", "x.dot");
  ASSERT_FALSE(not_dot.has_value());
}

}  // namespace
}  // namespace kvp::pddl
