#include "client/web/svg_ids.h"

#include <charconv>
#include <optional>

#include <fmt/format.h>

#include "client/render.h"

namespace kvp::client::web {

namespace {

std::optional<size_t> parse_index(std::string_view s) {
  size_t v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

const char* node_kind_class(const msg::PlanNode& n) {
  if (n.kind == msg::NodeKind::kGoal) return "goal";
  if (n.kind == msg::NodeKind::kBranch) return "branch";
  if (!n.sensed.empty()) return "sensing";
  return "action";
}

std::string with_contract_ids(const std::string& svg, const msg::Plan& plan) {
  if (svg.find("kvp-node") != std::string::npos) return svg;
  std::string out;
  out.reserve(svg.size() + svg.size() / 8);
  size_t pos = 0;
  static constexpr std::string_view kOpen = "<g id=\"";
  while (true) {
    const size_t g = svg.find(kOpen, pos);
    if (g == std::string::npos) break;
    const size_t id_end = svg.find('"', g + kOpen.size());
    const size_t tag_end = svg.find('>', g);
    const size_t title = svg.find("<title>", g);
    const size_t title_end = title == std::string::npos ? title : svg.find("</title>", title);
    if (id_end == std::string::npos || tag_end == std::string::npos ||
        title_end == std::string::npos) {
      break;
    }
    const std::string_view tag(svg.data() + g, tag_end + 1 - g);
    const std::string_view name(svg.data() + title + 7, title_end - title - 7);
    std::string replacement;
    if (tag.ends_with("class=\"node\">")) {
      if (auto i = parse_index(name); i && *i < plan.nodes.size()) {
        const auto& n = plan.nodes[*i];
        replacement = fmt::format("<g id=\"r{}-s{}\" class=\"node kvp-node kvp-{}\">",
                                  plan.revision, n.step_id, node_kind_class(n));
      }
    } else if (tag.ends_with("class=\"edge\">")) {
      // "<from>&#45;&gt;<to>"
      const size_t arrow = name.find("&#45;&gt;");
      if (arrow != std::string_view::npos) {
        auto a = parse_index(name.substr(0, arrow));
        auto b = parse_index(name.substr(arrow + 9));
        if (a && b && *a < plan.nodes.size() && *b < plan.nodes.size()) {
          replacement = fmt::format("<g id=\"r{}-e{}-{}\" class=\"edge kvp-edge\">", plan.revision,
                                    plan.nodes[*a].step_id, plan.nodes[*b].step_id);
        }
      }
    }
    out.append(svg, pos, g - pos);
    if (replacement.empty()) {
      out.append(tag);
    } else {
      out += replacement;
    }
    pos = tag_end + 1;
  }
  out.append(svg, pos, std::string::npos);
  return out;
}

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
  return out;
}

}  // namespace kvp::client::web
