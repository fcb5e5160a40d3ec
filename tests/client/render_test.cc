// Unit tests of the plan renderings: DOT in the PO-PRP / CPOR form, JSON round trip, text tree,
// SVG and PNG through Graphviz's library.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "client/render.h"
#include "client/render_image.h"
#include "idl/msg/names.h"
#include "plans.h"

using namespace kvp;
using namespace kvp::client;

// The DOT line of node `index` (its "  <index> [" statement), "" when absent.
std::string dot_node(const std::string& dot, size_t index) {
  const std::string head = fmt::format("\n  {} [", index);
  const auto at = dot.find(head);
  if (at == std::string::npos) return "";
  return dot.substr(at + 3, dot.find('\n', at + 1) - at - 3);
}

TEST(RenderDot, EveryNodeNamesItsStepRobotRoleAndKind) {
  const auto dot = render_dot(test::branching_plan());
  EXPECT_EQ(dot.rfind("digraph plan {\n", 0), 0u) << dot;
  EXPECT_NE(dot.find(R"(label="request r1, revision 2")"), std::string::npos) << dot;
  EXPECT_EQ(dot_node(dot, 0),
            R"(0 [id="r2-s10", class="kvp-node kvp-action", label="r2:10  move robot1 hall )"
            R"(kitchen\nrobot1/base"];)");
  EXPECT_EQ(dot_node(dot, 1),
            R"(1 [id="r2-s11", class="kvp-node kvp-sensing", label="r2:11  sense-spillable )"
            R"~(cup1\nrobot1/force_sensor\nsenses spillable(cup1)", peripheries=2, )~"
            R"(fillcolor="#e3eefc"];)");
  EXPECT_EQ(dot_node(dot, 2),
            R"(2 [id="r2-s12", class="kvp-node kvp-branch", label="r2:12  spillable(cup1)?", )"
            R"(shape=diamond, style=filled];)");
  EXPECT_EQ(dot_node(dot, 4), R"(4 [id="r2-s14", class="kvp-node kvp-goal", label="r2:14  Goal!", )"
                              R"(shape=ellipse, peripheries=2];)");
  EXPECT_NE(dot.find(R"(  0 -> 1 [id="r2-e10-11", class="kvp-edge"];)"), std::string::npos) << dot;
  EXPECT_NE(dot.find(R"(  2 -> 3 [id="r2-e12-13", class="kvp-edge", label="true"];)"),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find(R"(  6 -> 8 [id="r2-e16-18", class="kvp-edge", label="blue"];)"),
            std::string::npos)
      << dot;
  EXPECT_EQ(dot.find("kvp-executed"), std::string::npos) << "no status, nothing executed";
}

TEST(RenderDot, EscapesQuotesAndBackslashes) {
  msg::Plan p;
  p.request_id = "r\"q";
  p.nodes.push_back(test::action(1, "say", {"\"hi\"", "a\\b"}, {}));
  const auto dot = render_dot(p);
  EXPECT_NE(dot.find(R"(label="r0:1  say \"hi\" a\\b\nrobot1/arm")"), std::string::npos) << dot;
  EXPECT_NE(dot.find(R"(label="request r\"q, revision 0")"), std::string::npos) << dot;
}

TEST(RenderDot, SingleOutcomeBranchIsStillABranch) {
  // A branch with only one outcome left (the other pruned) is still a branching node.
  msg::Plan p;
  p.request_id = "r";
  p.nodes.push_back(test::branch(1, "on(a,b)", {{test::flag(false), 1}}));
  p.nodes.push_back(test::goal(2));
  const auto dot = render_dot(p);
  EXPECT_NE(dot_node(dot, 0).find("kvp-branch"), std::string::npos) << dot;
  EXPECT_NE(dot.find(R"(0 -> 1 [id="r0-e1-2", class="kvp-edge", label="false"];)"),
            std::string::npos)
      << dot;
}

// The status of revision 2 of branching_plan after move, sensing (false) and sense-color,
// with the branch on color(cup1) taken "blue" and nothing running.
msg::ExecutionStatus status_after_blue() {
  msg::ExecutionStatus s;
  s.request_id = "r1";
  s.revision = 2;
  s.state = msg::RequestState::kSucceeded;
  auto step = [&](uint32_t id, const char* action) {
    msg::ExecutedStep e;
    e.revision = 2;
    e.step_id = id;
    e.action = action;
    e.robot_id = "r07";
    e.state = msg::NodeState::kDone;
    s.executed.push_back(e);
  };
  step(10, "move");
  step(11, "sense-spillable");
  step(15, "sense-color");
  s.branches.push_back({12, test::flag(false), 2});
  s.branches.push_back({16, test::value("blue"), 0});  // 0: the status's own revision
  return s;
}

TEST(RenderDot, StatusMarksTheExecutedPathAndOnlyIt) {
  const auto plan = test::branching_plan();
  const auto status = status_after_blue();
  const auto dot = render_dot(plan, &status);
  for (size_t i : {0, 1, 2, 5, 6, 8}) {
    EXPECT_NE(dot_node(dot, i).find("kvp-executed"), std::string::npos) << i << "\n" << dot;
  }
  for (size_t i : {3, 4, 7}) {
    EXPECT_EQ(dot_node(dot, i).find("kvp-executed"), std::string::npos) << i << "\n" << dot;
  }
  for (const char* e : {"r2-e10-11", "r2-e11-12", "r2-e12-15", "r2-e15-16", "r2-e16-18"}) {
    EXPECT_NE(dot.find(fmt::format(R"(id="{}", class="kvp-edge kvp-taken")", e)), std::string::npos)
        << e << "\n"
        << dot;
  }
  for (const char* e : {"r2-e12-13", "r2-e13-14", "r2-e16-17"}) {
    EXPECT_NE(dot.find(fmt::format(R"(id="{}", class="kvp-edge")", e)), std::string::npos)
        << e << " is not on the executed path\n"
        << dot;
  }
  EXPECT_EQ(dot.find("kvp-current"), std::string::npos) << dot;
  // move names no robot in a fleet plan: the one that ran it is shown.
  auto fleet_plan = plan;
  fleet_plan.nodes[0].robot_id.clear();
  EXPECT_NE(dot_node(render_dot(fleet_plan, &status), 0).find(R"(\nr07/base")"), std::string::npos)
      << render_dot(fleet_plan, &status);
}

TEST(RenderDot, CurrentAndFailedStepsAndOtherRevisions) {
  const auto plan = test::branching_plan();
  auto status = status_after_blue();
  status.state = msg::RequestState::kExecuting;
  status.executed.resize(2);  // move done, sense-spillable running
  status.executed[1].state = msg::NodeState::kActive;
  status.branches.clear();
  status.in_flight.command_id = 4;
  status.in_flight.step_id = 11;
  auto dot = render_dot(plan, &status);
  EXPECT_NE(dot_node(dot, 1).find("kvp-current"), std::string::npos) << dot;
  EXPECT_NE(dot_node(dot, 1).find("penwidth=3"), std::string::npos) << dot;
  EXPECT_NE(dot.find(R"(id="r2-e10-11", class="kvp-edge kvp-taken")"), std::string::npos) << dot;
  EXPECT_NE(dot.find(R"(id="r2-e11-12", class="kvp-edge")"), std::string::npos) << dot;
  status.executed[1].state = msg::NodeState::kFailed;
  status.in_flight = {};
  status.state = msg::RequestState::kFailed;
  dot = render_dot(plan, &status);
  EXPECT_NE(dot_node(dot, 1).find("kvp-failed"), std::string::npos) << dot;
  EXPECT_EQ(dot.find("kvp-current"), std::string::npos) << dot;
  // A status of revision 3 marks nothing in revision 2's picture.
  for (auto& e : status.executed) e.revision = 3;
  status.revision = 3;
  EXPECT_EQ(render_dot(plan, &status), render_dot(plan));
}

// Seeded random plans: every node and edge gets an id, ids are unique, and a long straight run
// is folded into rows of at most four.
TEST(RenderDot, RandomPlansHaveUniqueIdsAndFoldedRuns) {
  std::mt19937 rng(17);
  for (int round = 0; round < 200; ++round) {
    msg::Plan p;
    p.request_id = fmt::format("rand-{}", round);
    p.revision = 1 + round % 3;
    const size_t n = 1 + rng() % 60;
    for (size_t i = 0; i < n; ++i) {
      std::vector<msg::PlanEdge> edges;
      if (i + 1 < n) {
        edges.push_back({{}, static_cast<uint32_t>(i + 1)});
        if (rng() % 5 == 0) edges.push_back({test::flag(true), static_cast<uint32_t>(i + 1)});
        if (rng() % 7 == 0 && i + 2 < n) edges.push_back({{}, static_cast<uint32_t>(i + 2)});
      }
      p.nodes.push_back(edges.empty() ? test::goal(static_cast<uint32_t>(100 + i))
                                      : test::action(static_cast<uint32_t>(100 + i), "a",
                                                     {fmt::format("x{}", i)}, edges));
    }
    const auto dot = render_dot(p);
    std::set<std::string> ids;
    size_t count = 0;
    for (size_t at = dot.find("id=\""); at != std::string::npos; at = dot.find("id=\"", at + 1)) {
      ids.insert(dot.substr(at, dot.find('"', at + 4) - at));
      ++count;
    }
    size_t edges = 0;
    for (const auto& node : p.nodes) edges += node.edges.size();
    EXPECT_EQ(count, n + edges) << dot;
    EXPECT_EQ(ids.size(), count) << "duplicate ids\n" << dot;
    for (size_t at = dot.find("{rank=same;"); at != std::string::npos;
         at = dot.find("{rank=same;", at + 1)) {
      const auto row = dot.substr(at, dot.find('}', at) - at);
      EXPECT_LE(std::count(row.begin(), row.end(), ';'), 5) << row;
    }
  }
}

// A large plan's labels are one line each (what a browser lays out is halved), with the same
// content; a plan of up to 500 nodes keeps robot/role and what it senses on lines of their own.
TEST(RenderDot, LargePlansHaveOneLineLabelsWithTheSameContent) {
  std::mt19937 rng(23);
  for (const size_t n : {size_t{40}, size_t{500}, size_t{501}, size_t{2000}}) {
    msg::Plan p;
    p.request_id = "big";
    p.revision = 1;
    for (size_t i = 0; i < n; ++i) {
      const auto step = static_cast<uint32_t>(100 + i);
      if (i + 1 == n) {
        p.nodes.push_back(test::goal(step));
        continue;
      }
      auto a = test::action(step, "move", {fmt::format("c{}", rng() % 50)},
                            {{{}, static_cast<uint32_t>(i + 1)}});
      a.robot_id = "r1";
      a.role = msg::Role::kArm;
      if (rng() % 4 == 0) a.sensed = fmt::format("isSpillable(c{})", i);
      p.nodes.push_back(a);
    }
    const auto dot = render_dot(p);
    for (size_t i = 0; i + 1 < n; ++i) {
      const auto node = dot_node(dot, i);
      ASSERT_FALSE(node.empty()) << i;
      EXPECT_EQ(node.find("\\n") != std::string::npos, n <= 500) << node;
      EXPECT_NE(node.find(n <= 500 ? "\\nr1/arm" : "  (r1/arm)"), std::string::npos) << node;
      if (!p.nodes[i].sensed.empty()) {
        EXPECT_NE(node.find("senses " + p.nodes[i].sensed), std::string::npos) << node;
      }
    }
  }
}

TEST(RenderImage, ALongStraightPlanIsNotAStrip) {
  msg::Plan p;
  p.request_id = "long";
  for (uint32_t i = 0; i < 31; ++i)
    p.nodes.push_back(test::action(i, "step", {"a", "b"}, {{{}, i + 1}}));
  p.nodes.push_back(test::goal(31));
  auto svg = render_svg(p);
  ASSERT_TRUE(svg) << svg.error().message;
  // <svg width="NNNpt" height="MMMpt" ...>
  const auto number = [&](const char* key) {
    const auto at = svg->find(key);
    return at == std::string::npos ? 0.0 : std::stod(svg->substr(at + std::strlen(key)));
  };
  const double w = number("width=\""), h = number("height=\"");
  ASSERT_GT(w, 0);
  EXPECT_LT(h / w, 2.5) << w << " x " << h;
  // Graphviz writes '-' in attributes as "&#45;": the DOM sees id "r0-s5", class kvp-node.
  EXPECT_NE(svg->find(R"(id="r0&#45;s5" class="node kvp&#45;node kvp&#45;action")"),
            std::string::npos)
      << *svg;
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

TEST(RenderImage, SvgAndPngInProcess) {
  auto svg = render_svg(test::branching_plan());
  ASSERT_TRUE(svg) << svg.error().message;
  EXPECT_NE(svg->find("<svg"), std::string::npos);
  EXPECT_NE(svg->find("Goal!"), std::string::npos);
  EXPECT_NE(svg->find("spillable(cup1)"), std::string::npos);
  auto png = render_image(test::branching_plan(), nullptr, ImageFormat::kPng);
  ASSERT_TRUE(png) << png.error().message;
  ASSERT_GT(png->size(), 24u);
  EXPECT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(image_format("png"), ImageFormat::kPng);
  EXPECT_EQ(image_format("jpeg"), std::nullopt);
}

// Graphviz keeps global state: concurrent callers are serialized and each gets its own,
// complete picture (the same one for the same plan).
TEST(RenderImage, ConcurrentCallersGetTheSamePicture) {
  const auto plan = test::branching_plan();
  const auto expected = render_svg(plan);
  ASSERT_TRUE(expected);
  std::vector<std::string> got(8);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i) {
    threads.emplace_back([&, i] {
      for (int k = 0; k < 5; ++k) {
        auto svg = render_svg(plan);
        got[i] = svg ? *svg : svg.error().message;
        if (got[i] != *expected) return;
      }
    });
  }
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g, *expected);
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
