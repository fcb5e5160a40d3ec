#include "server/core/motion_payload.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace kvp::server::core {

namespace {

constexpr std::string_view kMagic = "motion";
constexpr int kVersion = 1;

void put(std::string& out, double v) { fmt::format_to(std::back_inserter(out), " {}", v); }

void put_points(std::string& out, const std::vector<TimedPoint>& points) {
  for (const auto& p : points) {
    put(out, p.t);
    for (double q : p.q) put(out, q);
  }
}

// Token reader over space-separated text.
class Reader {
 public:
  explicit Reader(std::string_view text) : text_(text) {}
  bool done() {
    skip();
    return pos_ >= text_.size();
  }
  std::expected<std::string_view, std::string> word(std::string_view what) {
    skip();
    if (pos_ >= text_.size()) return std::unexpected(fmt::format("missing {}", what));
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != ' ') ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::expected<double, std::string> number(std::string_view what) {
    auto w = word(what);
    if (!w) return std::unexpected(w.error());
    double v = 0;
    const auto [end, ec] = std::from_chars(w->data(), w->data() + w->size(), v);
    if (ec != std::errc() || end != w->data() + w->size()) {
      return std::unexpected(fmt::format("{}: '{}' is not a number", what, *w));
    }
    if (!std::isfinite(v)) return std::unexpected(fmt::format("{}: not finite", what));
    return v;
  }
  std::expected<size_t, std::string> count(std::string_view what) {
    auto w = word(what);
    if (!w) return std::unexpected(w.error());
    size_t v = 0;
    const auto [end, ec] = std::from_chars(w->data(), w->data() + w->size(), v);
    if (ec != std::errc() || end != w->data() + w->size() || v > 1'000'000) {
      return std::unexpected(fmt::format("{}: '{}' is not a count", what, *w));
    }
    return v;
  }

 private:
  void skip() {
    while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_;
  }
  std::string_view text_;
  size_t pos_ = 0;
};

std::expected<std::vector<TimedPoint>, std::string> read_points(Reader& r, size_t count,
                                                                size_t width,
                                                                std::string_view what) {
  std::vector<TimedPoint> points(count);
  for (size_t i = 0; i < count; ++i) {
    const std::string label = fmt::format("{} point {}", what, i);
    auto t = r.number(label + " time");
    if (!t) return std::unexpected(t.error());
    if (i > 0 && !(*t > points[i - 1].t)) {
      return std::unexpected(fmt::format("{}: time {} not after {}", label, *t, points[i - 1].t));
    }
    points[i].t = *t;
    points[i].q.resize(width);
    for (size_t k = 0; k < width; ++k) {
      auto v = r.number(fmt::format("{} value {}", label, k));
      if (!v) return std::unexpected(v.error());
      points[i].q[k] = *v;
    }
  }
  return points;
}

}  // namespace

std::string encode_motion(const MotionPayload& m) {
  std::string out = fmt::format("{} {} base", kMagic, kVersion);
  put(out, m.base_goal.x);
  put(out, m.base_goal.y);
  put(out, m.base_goal.yaw);
  if (!m.base.empty()) {
    fmt::format_to(std::back_inserter(out), " basetraj {}", m.base.size());
    put_points(out, m.base);
  }
  if (!m.joint_names.empty() || !m.arm.empty()) {
    fmt::format_to(std::back_inserter(out), " joints {}", m.joint_names.size());
    for (const auto& name : m.joint_names) out += " " + name;
    fmt::format_to(std::back_inserter(out), " arm {}", m.arm.size());
    put_points(out, m.arm);
  }
  return out;
}

bool is_motion_payload(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  return text.starts_with("motion ");
}

std::expected<MotionPayload, std::string> decode_motion(std::string_view text) {
  auto fail = [](const std::string& why) {
    return std::unexpected(fmt::format("motion payload: {}", why));
  };
  if (text.find_first_of("\n\r\t") != std::string_view::npos) {
    return fail("contains a tab or a line break");
  }
  Reader r(text);
  auto magic = r.word("the 'motion' tag");
  if (!magic) return fail(magic.error());
  if (*magic != kMagic) return fail(fmt::format("starts with '{}', not 'motion'", *magic));
  auto version = r.count("version");
  if (!version) return fail(version.error());
  if (*version != kVersion)
    return fail(fmt::format("version {} (this reads {})", *version, kVersion));
  MotionPayload m;
  auto tag = r.word("'base'");
  if (!tag) return fail(tag.error());
  if (*tag != "base") return fail(fmt::format("expected 'base', got '{}'", *tag));
  for (double* v : {&m.base_goal.x, &m.base_goal.y, &m.base_goal.yaw}) {
    auto x = r.number("base pose");
    if (!x) return fail(x.error());
    *v = *x;
  }
  while (!r.done()) {
    auto section = r.word("section");
    if (*section == "basetraj" && m.base.empty()) {
      auto n = r.count("base point count");
      if (!n) return fail(n.error());
      auto points = read_points(r, *n, 3, "base");
      if (!points) return fail(points.error());
      m.base = std::move(*points);
    } else if (*section == "joints" && m.joint_names.empty() && m.arm.empty()) {
      auto n = r.count("joint count");
      if (!n) return fail(n.error());
      for (size_t i = 0; i < *n; ++i) {
        auto name = r.word(fmt::format("joint name {}", i));
        if (!name) return fail(name.error());
        m.joint_names.emplace_back(*name);
      }
      auto arm = r.word("'arm'");
      if (!arm) return fail(arm.error());
      if (*arm != "arm") return fail(fmt::format("expected 'arm', got '{}'", *arm));
      auto count = r.count("arm point count");
      if (!count) return fail(count.error());
      auto points = read_points(r, *count, *n, "arm");
      if (!points) return fail(points.error());
      m.arm = std::move(*points);
    } else {
      return fail(fmt::format("unexpected '{}'", *section));
    }
  }
  return m;
}

}  // namespace kvp::server::core
