// The SVG contract ids (client/web/svg_ids.h) on Graphviz's real output of random plans.
#include "client/web/svg_ids.h"

#include <gtest/gtest.h>

#include <random>

#include <fmt/format.h>

#include "client/render.h"
#include "client/render_image.h"
#include "plan_gen.h"

using namespace kvp;

namespace {

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

}  // namespace

// The page's contract on what it is served: render_svg's SVG after compact_svg.
TEST(SvgIds, EveryNodeAndEdgeOfRandomPlansHasItsContractIdOnce) {
  std::mt19937 rng(1805);
  for (int round = 0; round < 12; ++round) {
    const uint32_t rev = 1 + static_cast<uint32_t>(rng() % 5);
    const auto plan = test::web::random_plan(rng, "s", rev, 5 + rng() % 120);
    auto svg = client::render_svg(plan);
    ASSERT_TRUE(svg) << svg.error().message;
    const auto out = client::web::compact_svg(*svg);
    size_t edges = 0;
    for (const auto& n : plan.nodes) {
      const std::string id = fmt::format("id=\"r{}-s{}\"", rev, n.step_id);
      EXPECT_EQ(count(out, id), 1u) << id;
      EXPECT_EQ(count(out, id + " class=\"node kvp-node kvp-" + client::node_kind_name(n) + "\""),
                1u)
          << id;
      for (const auto& e : n.edges) {
        ++edges;
        const std::string eid = fmt::format("id=\"r{}-e{}-{}\" class=\"edge kvp-edge", rev,
                                            n.step_id, plan.nodes[e.child].step_id);
        EXPECT_GE(count(out, eid), 1u) << eid;
      }
    }
    EXPECT_EQ(count(out, "kvp-node"), plan.nodes.size());
    EXPECT_EQ(count(out, "class=\"edge kvp-edge"), edges);
    EXPECT_EQ(count(out, "&#45;"), 0u);
    EXPECT_EQ(count(out, "<text"), count(*svg, "<text"));
  }
}

TEST(SvgIds, CompactingDropsCommentsAndTitlesAndKeepsEveryIdAndShape) {
  std::mt19937 rng(77);
  for (int round = 0; round < 4; ++round) {
    const auto plan = test::web::random_plan(rng, "s", 1, 10 + rng() % 200);
    auto svg = client::render_svg(plan);
    ASSERT_TRUE(svg) << svg.error().message;
    std::string full = *svg;  // Graphviz's, with '-' as the page reads it
    for (size_t at = full.find("&#45;"); at != std::string::npos; at = full.find("&#45;", at)) {
      full.replace(at, 5, "-");
    }
    const auto small = client::web::compact_svg(full);
    EXPECT_EQ(count(small, "<!--"), 0u);
    EXPECT_EQ(count(small, "<title>"), 0u);
    EXPECT_LT(small.size(), full.size());
    for (const char* kept : {"kvp-node", "kvp-edge", "<text", "<ellipse", "<polygon", "<path",
                             "</g>", "<svg", "</svg>"}) {
      EXPECT_EQ(count(small, kept), count(full, kept)) << kept;
    }
  }
}

// The labels' font and anchor move to the root once; every <text> that had them inherits
// them, any other font or anchor stays on its element.
TEST(SvgIds, TextStyleIsInheritedFromTheRoot) {
  std::mt19937 rng(1812);
  for (int round = 0; round < 6; ++round) {
    const auto plan = test::web::random_plan(rng, "t", 1, 10 + rng() % 150);
    auto svg = client::render_svg(plan);
    ASSERT_TRUE(svg) << svg.error().message;
    const auto out = client::web::compact_svg(*svg);
    const size_t texts = count(*svg, "<text");
    ASSERT_GT(texts, plan.nodes.size());
    EXPECT_EQ(count(out, "<text"), texts);
    EXPECT_EQ(count(out, "text-anchor=\"middle\""), 0u);
    EXPECT_EQ(count(out, "<svg style=\"font-family:"), 1u);
    EXPECT_EQ(count(out, ";text-anchor:middle\""), 1u);
    // Whatever anchors or fonts differed are still there, each as often.
    EXPECT_EQ(count(out, "text-anchor=\"start\""), count(*svg, "text-anchor=\"start\""));
    EXPECT_EQ(count(out, "text-anchor=\"end\""), count(*svg, "text-anchor=\"end\""));
    EXPECT_EQ(count(out, "font-family="), count(*svg, "font-family=") - texts);
    // A mutation of one label's font (a seeded random one, not the first) survives.
    std::string odd = *svg;
    size_t at = odd.find("<text");
    for (size_t k = 1 + rng() % (texts - 1); k > 0; --k) at = odd.find("<text", at + 1);
    const size_t f = odd.find("font-family=\"", at);
    odd.insert(f + 13, "Courier,");
    EXPECT_EQ(count(client::web::compact_svg(odd), "font-family=\"Courier,"), 1u);
  }
}
