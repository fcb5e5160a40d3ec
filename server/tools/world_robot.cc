#include "server/tools/world_robot.h"

#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace kvp::server::tools {

std::expected<std::optional<core::RobotPlacement>, std::string> load_world_robot(
    const std::string& path) {
  const auto at = [&](const YAML::Node& n) {
    return fmt::format("{}:{}:{}", path, n.Mark().line + 1, n.Mark().column + 1);  // 0-based
  };
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node robots = root["robots"];
    if (!robots || !robots.IsSequence() || robots.size() == 0) return std::nullopt;
    const YAML::Node r = robots[0];
    core::RobotPlacement out;
    if (r["id"]) out.id = r["id"].as<std::string>();
    if (const YAML::Node p = r["base_pose"]) {
      if (!p.IsSequence() || p.size() != 3) {
        return std::unexpected(
            fmt::format("{}: robot {}: base_pose is [x, y, theta]", at(p), out.id));
      }
      out.base = {p[0].as<double>(), p[1].as<double>(), p[2].as<double>()};
      if (!std::isfinite(out.base.x) || !std::isfinite(out.base.y) ||
          !std::isfinite(out.base.yaw)) {
        return std::unexpected(fmt::format("{}: robot {}: base_pose is not finite", at(p), out.id));
      }
    }
    if (const YAML::Node j = r["joints"]) {
      if (!j.IsMap()) {
        return std::unexpected(
            fmt::format("{}: robot {}: joints is a map name: value", at(j), out.id));
      }
      for (const auto& kv : j) {
        out.joint_names.push_back(kv.first.as<std::string>());
        out.joint_positions.push_back(kv.second.as<double>());
      }
    }
    return out;
  } catch (const YAML::Exception& e) {
    return std::unexpected(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace kvp::server::tools
