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
  return plain;
}

}  // namespace kvp::client::web
