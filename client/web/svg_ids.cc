#include "client/web/svg_ids.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace kvp::client::web {

std::string compact_svg(const std::string& svg) {
  std::string out;
  out.reserve(svg.size());
  size_t pos = 0;
  while (pos < svg.size()) {
    const size_t comment = svg.find("<!--", pos);
    const size_t title = svg.find("<title>", pos);
    const size_t next = std::min(comment, title);
    if (next == std::string::npos) break;
    const bool is_comment = next == comment;
    const size_t end = is_comment ? svg.find("-->", next) : svg.find("</title>", next);
    if (end == std::string::npos) break;
    out.append(svg, pos, next - pos);
    pos = end + (is_comment ? 3 : 8);
    if (pos < svg.size() && svg[pos] == '\n') ++pos;  // the line it stood on
  }
  out.append(svg, pos, std::string::npos);
  // Graphviz writes '-' as "&#45;" in attributes and text: the same character, 4 bytes less
  // each, and ids that read as the contract names them.
  std::string plain;
  plain.reserve(out.size());
  for (size_t at = 0;;) {
    const size_t hit = out.find("&#45;", at);
    plain.append(out, at, hit == std::string::npos ? std::string::npos : hit - at);
    if (hit == std::string::npos) break;
    plain += '-';
    at = hit + 5;
  }
  return rounded_boxes_as_rects(inherit_text_style(plain));
}

namespace {

// `text` without every occurrence of `cut`.
std::string erase_all(const std::string& text, const std::string& cut) {
  std::string out;
  out.reserve(text.size());
  for (size_t at = 0;;) {
    const size_t hit = text.find(cut, at);
    out.append(text, at, hit == std::string::npos ? std::string::npos : hit - at);
    if (hit == std::string::npos) return out;
    at = hit + cut.size();
  }
}

}  // namespace

std::string inherit_text_style(const std::string& svg) {
  // The font every label has: the first <text>'s (render_dot sets one for the graph).
  const size_t text = svg.find("<text ");
  const size_t root = svg.find("<svg ");
  if (text == std::string::npos || root == std::string::npos || root > text) return svg;
  const std::string key = " font-family=\"";
  const size_t f = svg.find(key, text);
  const size_t close = svg.find('>', text);
  if (f == std::string::npos || f > close) return svg;
  const size_t end = svg.find('"', f + key.size());
  const std::string family = svg.substr(f + key.size(), end - f - key.size());
  if (family.find_first_of(";<>&") != std::string::npos) return svg;
  std::string out = erase_all(svg, key + family + "\"");
  out = erase_all(out, " text-anchor=\"middle\"");
  // Inherited by every element; an element's own attribute (another font or anchor) still wins.
  const size_t at = out.find("<svg ") + 5;
  out.insert(at, "style=\"font-family:" + family + ";text-anchor:middle\" ");
  return out;
}

namespace {

// The <rect> a rounded box path of Graphviz stands for (its `d` only M and C commands, every
// point within the corner radius of the bounding box's sides); nullopt for any other path.
std::optional<std::string> rect_of(std::string_view d) {
  if (d.empty() || d[0] != 'M') return std::nullopt;
  std::vector<double> v;
  for (size_t i = 1; i < d.size();) {
    const char c = d[i];
    if (c == ',' || c == ' ' || c == 'C') {
      ++i;
      continue;
    }
    double x = 0;
    auto [next, ec] = std::from_chars(d.data() + i, d.data() + d.size(), x);
    if (ec != std::errc()) return std::nullopt;  // another command letter: not a box
    v.push_back(x);
    i = static_cast<size_t>(next - d.data());
  }
  if (v.size() < 8 || v.size() % 2 != 0) return std::nullopt;
  double x0 = v[0], x1 = v[0], y0 = v[1], y1 = v[1];
  for (size_t i = 0; i < v.size(); i += 2) {
    x0 = std::min(x0, v[i]);
    x1 = std::max(x1, v[i]);
    y0 = std::min(y0, v[i + 1]);
    y1 = std::max(y1, v[i + 1]);
  }
  // The path starts where the top side's corner arc ends: its distance to the right side is
  // the radius.
  const double r = x1 - v[0];
  if (r < 0 || 2 * r > x1 - x0 || 2 * r > y1 - y0) return std::nullopt;
  for (size_t i = 0; i < v.size(); i += 2) {
    const double dx = std::min(v[i] - x0, x1 - v[i]), dy = std::min(v[i + 1] - y0, y1 - v[i + 1]);
    if (std::min(dx, dy) > 1e-6 && (dx > r + 1e-6 || dy > r + 1e-6)) return std::nullopt;
  }
  return fmt::format("x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" rx=\"{}\"", x0, y0, x1 - x0,
                     y1 - y0, r);
}

}  // namespace

std::string rounded_boxes_as_rects(const std::string& svg) {
  std::string out;
  out.reserve(svg.size());
  const std::string node = " class=\"node kvp-node";
  size_t at = 0;
  while (true) {
    const size_t g = svg.find(node, at);
    if (g == std::string::npos) break;
    const size_t end = svg.find("</g>", g);
    if (end == std::string::npos) break;
    out.append(svg, at, g - at);
    // Each <path .../> of the node's group.
    size_t p = g;
    while (true) {
      const size_t path = svg.find("<path ", p);
      if (path == std::string::npos || path > end) break;
      const size_t close = svg.find("/>", path);
      const size_t d = svg.find(" d=\"", path);
      if (close == std::string::npos || close > end || d == std::string::npos || d > close) break;
      const size_t d_end = svg.find('"', d + 4);
      auto rect = rect_of(std::string_view(svg).substr(d + 4, d_end - d - 4));
      out.append(svg, p, path - p);
      if (rect) {
        out += "<rect";
        out.append(svg, path + 5, d - path - 5);  // the other attributes (fill, stroke)
        out += ' ';
        out += *rect;
        out.append(svg, d_end + 1, close - d_end - 1);
        out += "/>";
      } else {
        out.append(svg, path, close + 2 - path);
      }
      p = close + 2;
    }
    out.append(svg, p, end - p);
    at = end;
  }
  out.append(svg, at, std::string::npos);
  return out;
}

}  // namespace kvp::client::web
