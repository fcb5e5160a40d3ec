// Strict reading of YAML configuration files (server.yaml, scenarios, robot-model sidecars).
//
// yaml-cpp accepts any key and reports a wrong type as "bad conversion" without saying where;
// a typo ("wrkers:") is then silently ignored. These helpers check every map against the keys a
// section allows and convert values with an error naming the position and the expected type:
//
//   constexpr std::string_view kTopKeys[] = {"name", "workers"};   // one table per section
//   util::check_keys(root, kTopKeys, "top level");
//   const auto workers = util::value_or<size_t>(root, "workers", 2);
//
// Errors are thrown as util::YamlError, whose message starts with "LINE:COLUMN: " (1-based)
// so that the caller prefixes the file name once: "deploy/server.yaml:5:1: unknown key
// 'wrkers' at top level (did you mean 'workers'?); allowed: dds, workers". Each parser catches
// YamlError (and YAML::Exception, see describe()) where it turns errors into its own type.
//
// Thread safety: the functions are pure; nodes are read only (const access, nothing inserted).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace kvp::util {

/// A configuration error; what() is "LINE:COLUMN: message", or just the message when the
/// position is unknown.
class YamlError : public std::runtime_error {
 public:
  YamlError(std::string position, const std::string& message)
      : std::runtime_error(position.empty() ? message : position + ": " + message),
        position_(std::move(position)) {}
  /// "LINE:COLUMN" (1-based), or "".
  const std::string& position() const { return position_; }

 private:
  std::string position_;
};

/// "LINE:COLUMN" of a node (1-based), or "" when yaml-cpp has no mark for it.
std::string position(const YAML::Node& node);

/// Throws YamlError "LINE:COLUMN: why" at `node`.
[[noreturn]] void fail(const YAML::Node& node, std::string_view why);

/// "ORIGIN:LINE:COLUMN: message" (or "ORIGIN: message" without a position), for the error
/// reported to the user; `origin` is the file name (or "request:ID" and the like).
std::string located(std::string_view origin, const YamlError& e);
/// The same for a yaml-cpp exception (syntax error, bad conversion), yaml-cpp's own
/// "yaml-cpp: error at line" prefix dropped.
std::string located(std::string_view origin, const YAML::Exception& e);

/// Requires `node` to be a map whose keys are all in `allowed`; `section` names it in errors.
/// An unknown key is reported at its own position with the closest allowed key and the list.
void check_keys(const YAML::Node& node, std::span<const std::string_view> allowed,
                std::string_view section);

/// The closest key of `allowed` to `key` by edit distance, or "" when none is close (more than
/// a third of the key's letters would change).
std::string_view closest(std::string_view key, std::span<const std::string_view> allowed);

namespace detail {
/// How errors name the type expected ("a non-negative integer"); defined for the types below.
template <typename T>
std::string_view type_name();
template <>
std::string_view type_name<std::string>();
template <>
std::string_view type_name<bool>();
template <>
std::string_view type_name<double>();
template <>
std::string_view type_name<int>();
template <>
std::string_view type_name<std::uint32_t>();
template <>
std::string_view type_name<std::uint64_t>();
}  // namespace detail

/// `node` converted to T; a wrong type is a YamlError naming `what`, the expected type and the
/// text found ("12:10: workers: expected a non-negative integer, found 'two'").
template <typename T>
T value(const YAML::Node& node, std::string_view what) {
  if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    if (!node.IsSequence()) fail(node, std::string(what) + ": expected a list of strings");
    std::vector<std::string> out;
    for (const auto& item : node) out.push_back(value<std::string>(item, what));
    return out;
  } else {
    if (!node.IsScalar()) {
      fail(node, std::string(what) + ": expected " + std::string(detail::type_name<T>()));
    }
    if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
      // yaml-cpp converts "-1" to a huge unsigned value.
      if (node.Scalar().starts_with('-')) {
        fail(node, std::string(what) + ": expected " + std::string(detail::type_name<T>()) +
                       ", found '" + node.Scalar() + "'");
      }
    }
    T out{};
    if (!YAML::convert<T>::decode(node, out)) {
      fail(node, std::string(what) + ": expected " + std::string(detail::type_name<T>()) +
                     ", found '" + node.Scalar() + "'");
    }
    return out;
  }
}

/// parent[key] converted to T, or `fallback` when the key is absent.
template <typename T>
T value_or(const YAML::Node& parent, const char* key, T fallback) {
  const YAML::Node n = parent[key];
  if (!n) return fallback;
  return value<T>(n, key);
}

/// parent[key] converted to T; a missing key is an error at the parent's position.
template <typename T>
T required(const YAML::Node& parent, const char* key, std::string_view section) {
  const YAML::Node n = parent[key];
  if (!n) fail(parent, std::string(section) + ": '" + key + "' is missing");
  return value<T>(n, key);
}

}  // namespace kvp::util
