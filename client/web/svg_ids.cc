#include "client/web/svg_ids.h"

#include <algorithm>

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
  return inherit_text_style(plain);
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

}  // namespace kvp::client::web
