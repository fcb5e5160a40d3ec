#include "server/shell/world_file.h"

#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace kvp::server {

std::expected<std::map<std::string, core::LocationInfo>, std::string> load_world_locations(
    const std::string& path) {
  std::map<std::string, core::LocationInfo> out;
  const auto at = [&](const YAML::Node& n) {
    // yaml-cpp marks are 0-based.
    return fmt::format("{}:{}:{}", path, n.Mark().line + 1, n.Mark().column + 1);
  };
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node locations = root["locations"];
    if (!locations || !locations.IsSequence() || locations.size() == 0) {
      return std::unexpected(fmt::format("{}: the world file lists no 'locations'", path));
    }
    for (size_t i = 0; i < locations.size(); ++i) {
      const YAML::Node l = locations[i];
      const auto name = l["name"] ? l["name"].as<std::string>() : std::string();
      if (name.empty()) {
        return std::unexpected(fmt::format("{}: locations[{}] has no name", at(l), i));
      }
      const YAML::Node pose = l["pose"];
      if (!pose || !pose.IsSequence() || pose.size() < 3) {
        return std::unexpected(
            fmt::format("{}: location {}: 'pose' must be [x, y, z] (m)", at(l), name));
      }
      core::LocationInfo info;
      for (int k = 0; k < 3; ++k) info.position[k] = pose[k].as<double>();
      info.approach_yaw = l["yaw"] ? l["yaw"].as<double>() : 0.0;
      if (!info.position.allFinite() || !std::isfinite(info.approach_yaw)) {
        return std::unexpected(fmt::format("{}: location {}: pose is not finite", at(l), name));
      }
      if (!out.emplace(name, info).second) {
        return std::unexpected(fmt::format("{}: location {} is listed twice", at(l), name));
      }
    }
  } catch (const YAML::Exception& e) {
    return std::unexpected(fmt::format("{}: {}", path, e.what()));
  }
  return out;
}

}  // namespace kvp::server
