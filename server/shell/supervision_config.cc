#include "server/shell/supervision_config.h"

#include <cmath>

#include <fmt/format.h>

namespace kvp::server {
namespace {

std::string where(const std::string& path, const YAML::Node& node) {
  const auto m = node.Mark();
  return fmt::format("{}:{}:{}", path, m.line + 1, m.column + 1);
}

}  // namespace

std::expected<void, std::string> parse_supervision(const YAML::Node& node, const std::string& path,
                                                   EngineConfig& config) {
  if (!node.IsMap()) {
    return std::unexpected(fmt::format("{}: error: 'supervision' must be a map of {}",
                                       where(path, node), kSupervisionKeys));
  }
  struct Seconds {
    const char* key;
    double* value;
  };
  const Seconds seconds[] = {
      {"robot_wait", &config.robot_wait},         {"agent_stale_after", &config.agent_stale_after},
      {"ack_timeout", &config.ack_timeout},       {"query_period", &config.query_period},
      {"idle_grace", &config.idle_grace},         {"stop_timeout", &config.stop_timeout},
      {"replan_backoff", &config.replan_backoff}, {"lost_agent_wait", &config.lost_agent_wait},
  };
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>("");
    const auto at = where(path, kv.first);
    if (key == "max_resends") {
      int n = 0;
      if (!YAML::convert<int>::decode(kv.second, n) || n < 0) {
        return std::unexpected(
            fmt::format("{}: error: supervision.max_resends must be a count >= 0", at));
      }
      config.max_resends = n;
      continue;
    }
    bool known = false;
    for (const auto& s : seconds) {
      if (key != s.key) continue;
      known = true;
      double v = 0;
      if (!YAML::convert<double>::decode(kv.second, v) || !std::isfinite(v) || v < 0 ||
          (v == 0 && key != "replan_backoff")) {
        return std::unexpected(
            fmt::format("{}: error: supervision.{} must be a positive number of seconds", at, key));
      }
      *s.value = v;
    }
    if (!known) {
      return std::unexpected(fmt::format("{}: error: unknown key 'supervision.{}' (allowed: {})",
                                         at, key, kSupervisionKeys));
    }
  }
  return {};
}

}  // namespace kvp::server
