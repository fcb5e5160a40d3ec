// Unit tests of the plan renderings: DOT in the PO-PRP / CPOR form, JSON round trip, text tree,
// SVG through Graphviz.

#include <gtest/gtest.h>

#include <unistd.h>

#include "client/render.h"
#include "idl/msg/names.h"
#include "plans.h"

using namespace kvp;
using namespace kvp::client;

TEST(RenderDot, IsThePoPrpForm) {
  const std::string expected =
      "digraph plan {\n"
      "  0 [label=\"move robot1 hall kitchen\"];\n"
      "  1 [label=\"sense-spillable cup1\"];\n"
      "  2 [label=\"spillable(cup1)\", shape=box];\n"
      "  3 [label=\"pick cup1\"];\n"
      "  4 [label=\"Goal!\", peripheries=2];\n"
      "  5 [label=\"sense-color cup1\"];\n"
      "  6 [label=\"color(cup1)\", shape=box];\n"
      "  7 [label=\"Goal!\", peripheries=2];\n"
      "  8 [label=\"Goal!\", peripheries=2];\n"
      "  0 -> 1;\n"
      "  1 -> 2;\n"
      "  2 -> 3 [label=\"true\"];\n"
      "  2 -> 5 [label=\"false\"];\n"
      "  3 -> 4;\n"
      "  5 -> 6;\n"
      "  6 -> 7 [label=\"red\"];\n"
      "  6 -> 8 [label=\"blue\"];\n"
      "}\n";
  EXPECT_EQ(render_dot(test::branching_plan()), expected);
}

TEST(RenderDot, EscapesQuotesAndBackslashes) {
  msg::Plan p;
  p.request_id = "r";
  p.nodes.push_back(test::action(1, "say", {"\"hi\"", "a\\b"}, {}));
  EXPECT_NE(render_dot(p).find(R"(0 [label="say \"hi\" a\\b"];)"), std::string::npos)
      << render_dot(p);
}

TEST(RenderDot, SingleOutcomeBranchIsStillABox) {
  // A branch with only one outcome left (the other pruned) is still a branching node.
  msg::Plan p;
  p.request_id = "r";
  p.nodes.push_back(test::branch(1, "on(a,b)", {{test::flag(false), 1}}));
  p.nodes.push_back(test::goal(2));
  const auto dot = render_dot(p);
  EXPECT_NE(dot.find("0 [label=\"on(a,b)\", shape=box];"), std::string::npos) << dot;
  EXPECT_NE(dot.find("0 -> 1 [label=\"false\"];"), std::string::npos) << dot;
}

TEST(RenderJson, RoundTripsTheWholePlan) {
  const auto plan = test::branching_plan();
  const auto text = plan_to_json(plan).dump();
  auto back = plan_from_json(nlohmann::json::parse(text));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(*back, plan);
}

TEST(RenderJson, NamesTheTreeStructure) {
  const auto j = plan_to_json(test::branching_plan());
  EXPECT_EQ(j["status"], "solved");
  ASSERT_EQ(j["nodes"].size(), 9u);
  const auto& sense = j["nodes"][1];
  EXPECT_EQ(sense["kind"], "action");
  EXPECT_EQ(sense["role"], "force_sensor");
  EXPECT_EQ(sense["sensed"], "spillable(cup1)");
  const auto& branch = j["nodes"][2];
  EXPECT_EQ(branch["kind"], "branch");
  ASSERT_EQ(branch["edges"].size(), 2u);
  EXPECT_EQ(branch["edges"][0]["outcome"]["kind"], "bool");
  EXPECT_EQ(branch["edges"][0]["outcome"]["flag"], true);
  EXPECT_EQ(branch["edges"][1]["child"], 5);
  EXPECT_EQ(j["nodes"][6]["edges"][1]["outcome"]["value"], "blue");
  EXPECT_EQ(j["nodes"][8]["kind"], "goal");
}

TEST(RenderJson, ReadingNamesTheBadField) {
  auto j = plan_to_json(test::branching_plan());
  j["nodes"][3]["edges"][0]["child"] = 1;  // not a later node: a cycle
  auto bad = plan_from_json(j);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(bad.error().message.find("plan.nodes[3].edges[0].child"), std::string::npos)
      << bad.error().message;

  j = plan_to_json(test::branching_plan());
  j["nodes"][1]["role"] = "wheel";
  bad = plan_from_json(j);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("plan.nodes[1].role"), std::string::npos);

  j = plan_to_json(test::branching_plan());
  j.erase("request_id");
  bad = plan_from_json(j);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("plan.request_id is missing"), std::string::npos);
}

TEST(RenderText, IndentsBranchesUnderTheirLabels) {
  const std::string expected =
      "plan for r1 (revision 2, solved, 9 nodes, planned in 0.250 s)\n"
      "[r2:10] move robot1 hall kitchen  (robot1/base)\n"
      "[r2:11] sense-spillable cup1  (robot1/force_sensor)  senses spillable(cup1)\n"
      "[r2:12] branch on spillable(cup1)\n"
      "  true:\n"
      "    [r2:13] pick cup1  (robot1/arm)\n"
      "    [r2:14] Goal!\n"
      "  false:\n"
      "    [r2:15] sense-color cup1  (robot1/arm)  senses color(cup1)\n"
      "    [r2:16] branch on color(cup1)\n"
      "      red:\n"
      "        [r2:17] Goal!\n"
      "      blue:\n"
      "        [r2:18] Goal!\n";
  EXPECT_EQ(render_text(test::branching_plan()), expected);
}

TEST(RenderText, SharedNodeIsPrintedOnce) {
  msg::Plan p;
  p.request_id = "r";
  p.nodes.push_back(test::branch(1, "p", {{test::flag(true), 1}, {test::flag(false), 1}}));
  p.nodes.push_back(test::goal(2));
  const auto text = render_text(p);
  EXPECT_NE(text.find("[r0:2] Goal!"), std::string::npos) << text;
  EXPECT_NE(text.find("-> [r0:2]"), std::string::npos) << text;
}

TEST(RenderText, InvalidPlanShowsItsReason) {
  msg::Plan p;
  p.request_id = "r";
  p.revision = 1;
  p.status = msg::PlanStatus::kInvalid;
  p.reason = "unknown domain 'x'";
  const auto text = render_text(p);
  EXPECT_NE(text.find("invalid"), std::string::npos);
  EXPECT_NE(text.find("reason: unknown domain 'x'"), std::string::npos);
}

TEST(RenderSvg, RunsGraphvizWhenInstalled) {
  if (access("/usr/bin/dot", X_OK) != 0) GTEST_SKIP() << "Graphviz is not installed";
  auto svg = render_svg(test::branching_plan());
  ASSERT_TRUE(svg) << svg.error().message;
  EXPECT_NE(svg->find("<svg"), std::string::npos);
  EXPECT_NE(svg->find("Goal!"), std::string::npos);
  EXPECT_NE(svg->find("spillable(cup1)"), std::string::npos);
}

TEST(RenderSvg, MissingGraphvizIsAClearError) {
  auto svg = render_svg(test::branching_plan(), "kvp-no-such-dot-program");
  ASSERT_FALSE(svg);
  EXPECT_EQ(svg.error().code, ErrorCode::kTool);
  EXPECT_NE(svg.error().message.find("Graphviz"), std::string::npos);
  EXPECT_NE(svg.error().message.find("--format dot"), std::string::npos);
}

TEST(RenderSvg, FailingGraphvizIsAnError) {
  auto svg = render_svg(test::branching_plan(), "/bin/false");
  ASSERT_FALSE(svg);
  EXPECT_EQ(svg.error().code, ErrorCode::kTool);
}

TEST(Names, RoundTrip) {
  for (uint8_t i = 0; i <= msg::kPlanStatusMax; ++i) {
    const auto s = static_cast<msg::PlanStatus>(i);
    EXPECT_EQ(msg::plan_status_from_string(to_string(s)), s);
  }
  for (uint8_t i = 0; i <= msg::kRoleMax; ++i) {
    const auto r = static_cast<msg::Role>(i);
    EXPECT_EQ(msg::role_from_string(to_string(r)), r);
  }
  EXPECT_EQ(to_string(msg::RequestState::kCanceled), "canceled");
  EXPECT_FALSE(msg::plan_status_from_string("nope"));
}
