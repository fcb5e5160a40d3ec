// The SVG contract ids (client/web/svg_ids.h) on Graphviz's real output of random plans.
#include "client/web/svg_ids.h"

#include <gtest/gtest.h>

#include <array>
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
    for (const char* kept :
         {"kvp-node", "kvp-edge", "<text", "<ellipse", "<polygon", "</g>", "<svg", "</svg>"}) {
      EXPECT_EQ(count(small, kept), count(full, kept)) << kept;
    }
    // Every shape is kept: a node's rounded box as a rect (rounded_boxes_as_rects).
    EXPECT_EQ(count(small, "<path") + count(small, "<rect"), count(full, "<path"));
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

namespace {

// The bounds of every point of a path's d.
std::array<double, 4> bounds_of(const std::string& d) {
  std::array<double, 4> b = {1e300, -1e300, 1e300, -1e300};
  std::vector<double> v;
  std::string num;
  for (char c : d + " ") {
    if ((c >= '0' && c <= '9') || c == '.' || c == '-' || c == 'e') {
      num += c;
    } else if (!num.empty()) {
      v.push_back(std::stod(num));
      num.clear();
    }
  }
  for (size_t i = 0; i + 1 < v.size(); i += 2) {
    b = {std::min(b[0], v[i]), std::max(b[1], v[i]), std::min(b[2], v[i + 1]),
         std::max(b[3], v[i + 1])};
  }
  return b;
}

std::string attr(const std::string& tag, const std::string& name) {
  const size_t a = tag.find(" " + name + "=\"");
  if (a == std::string::npos) return "";
  const size_t s = a + name.size() + 3;
  return tag.substr(s, tag.find('"', s) - s);
}

}  // namespace

// Each node's rounded box path becomes a rect with the path's bounds and attributes; edges'
// paths stay paths.
TEST(SvgIds, RoundedBoxesBecomeRectsOfTheSameBounds) {
  std::mt19937 rng(1813);
  for (int round = 0; round < 6; ++round) {
    const auto plan = test::web::random_plan(rng, "q", 2, 10 + rng() % 150);
    auto rendered = client::render_svg(plan);
    ASSERT_TRUE(rendered) << rendered.error().message;
    std::string plain = *rendered;  // Graphviz writes '-' as "&#45;", in classes too
    for (size_t at = plain.find("&#45;"); at != std::string::npos; at = plain.find("&#45;", at)) {
      plain.replace(at, 5, "-");
    }
    const std::string* svg = &plain;
    // Before: the node paths in order, with their fill and bounds.
    std::vector<std::pair<std::string, std::array<double, 4>>> boxes;
    size_t edge_paths = 0;
    for (size_t g = svg->find("<g id="); g != std::string::npos; g = svg->find("<g id=", g + 1)) {
      const size_t end = svg->find("</g>", g);
      const bool node = svg->compare(svg->find("class=", g), 20, "class=\"node kvp-node") == 0;
      const bool edge = svg->compare(svg->find("class=", g), 20, "class=\"edge kvp-edge") == 0;
      for (size_t p = svg->find("<path ", g); p != std::string::npos && p < end;
           p = svg->find("<path ", p + 1)) {
        const std::string tag = svg->substr(p, svg->find("/>", p) - p);
        if (node)
          boxes.emplace_back(attr(tag, "fill"), bounds_of(attr(tag, "d")));
        else if (edge)
          ++edge_paths;
      }
    }
    ASSERT_FALSE(boxes.empty());
    const auto out = client::web::compact_svg(*svg);
    EXPECT_EQ(count(out, "<path "), edge_paths);
    size_t i = 0;
    for (size_t r = out.find("<rect "); r != std::string::npos;
         r = out.find("<rect ", r + 1), ++i) {
      ASSERT_LT(i, boxes.size());
      const std::string tag = out.substr(r, out.find("/>", r) - r);
      const auto& [fill, b] = boxes[i];
      EXPECT_EQ(attr(tag, "fill"), fill);
      EXPECT_NEAR(std::stod(attr(tag, "x")), b[0], 1e-6);
      EXPECT_NEAR(std::stod(attr(tag, "width")), b[1] - b[0], 1e-6);
      EXPECT_NEAR(std::stod(attr(tag, "y")), b[2], 1e-6);
      EXPECT_NEAR(std::stod(attr(tag, "height")), b[3] - b[2], 1e-6);
      const double rx = std::stod(attr(tag, "rx"));
      EXPECT_GT(rx, 0);
      EXPECT_LE(2 * rx, b[1] - b[0]);
    }
    EXPECT_EQ(i, boxes.size());
  }
}
