#include "geometry/util/strict_yaml.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace kvp::util {

std::string position(const YAML::Node& node) {
  if (!node.IsDefined()) return "";
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return "";
  // yaml-cpp's marks are 0-based.
  return fmt::format("{}:{}", mark.line + 1, mark.column + 1);
}

void fail(const YAML::Node& node, std::string_view why) {
  throw YamlError(position(node), std::string(why));
}

std::string located(std::string_view origin, const YamlError& e) {
  return e.position().empty() ? fmt::format("{}: {}", origin, e.what())
                              : fmt::format("{}:{}", origin, e.what());
}

std::string located(std::string_view origin, const YAML::Exception& e) {
  if (e.mark.is_null()) return fmt::format("{}: {}", origin, e.msg);
  return fmt::format("{}:{}:{}: {}", origin, e.mark.line + 1, e.mark.column + 1, e.msg);
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string_view closest(std::string_view key, std::span<const std::string_view> allowed) {
  std::string_view best;
  std::size_t best_distance = key.size() / 3 + 1;
  for (std::string_view candidate : allowed) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

void check_keys(const YAML::Node& node, std::span<const std::string_view> allowed,
                std::string_view section) {
  if (!node.IsMap()) fail(node, fmt::format("{}: expected a map", section));
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) fail(kv.first, fmt::format("{}: keys must be names", section));
    const std::string& key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string_view near = closest(key, allowed);
    fail(kv.first, fmt::format("unknown key '{}' in {}{}; allowed: {}", key, section,
                               near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                               fmt::join(allowed, ", ")));
  }
}

namespace detail {
template <>
std::string_view type_name<std::string>() {
  return "a string";
}
template <>
std::string_view type_name<bool>() {
  return "true or false";
}
template <>
std::string_view type_name<double>() {
  return "a number";
}
template <>
std::string_view type_name<int>() {
  return "an integer";
}
template <>
std::string_view type_name<std::uint32_t>() {
  return "a non-negative integer";
}
template <>
std::string_view type_name<std::uint64_t>() {
  return "a non-negative integer";
}
}  // namespace detail

}  // namespace kvp::util
