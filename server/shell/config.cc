#include "server/shell/config.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "knowledge/parser.h"
#include "server/core/geometric_oracle.h"
#include "server/shell/supervision_config.h"

namespace kvp::server {

std::expected<FullConfig, std::string> load_config(const std::string& path) {
  FullConfig out;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const auto base = std::filesystem::path(path).parent_path();
    if (const auto dds = root["dds"]) {
      out.server.dds.domain_id = dds["domain_id"].as<uint32_t>(0);
      out.server.dds.config = dds["config"].as<std::string>("");
    }
    out.server.workers = root["workers"].as<size_t>(2);
    out.server.instances_kept = std::max<size_t>(1, root["instances_kept"].as<size_t>(200));
    out.server.engine.finished_kept = root["finished_kept"].as<size_t>(1000);
    if (const auto j = root["journal"]) {
      // Relative to the working directory, not to the configuration (which may be read-only).
      out.server.journal = j.as<std::string>("");
    }
    out.core.default_time_limit = root["default_time_limit"].as<double>(10.0);
    out.server.engine.default_max_replans = root["max_replans"].as<uint32_t>(3);
    if (const auto sup = root["supervision"]) {
      if (auto ok = parse_supervision(sup, path, out.server.engine); !ok) {
        return std::unexpected(ok.error());
      }
    }
    if (const auto s = root["world_sources"]) {
      out.server.world_sources = s.as<std::vector<std::string>>();
    }
    if (const auto r = root["robots"]) out.server.robots = r.as<std::vector<std::string>>();
    const auto domains = root["domains"];
    if (!domains || !domains.IsSequence() || domains.size() == 0) {
      return std::unexpected(fmt::format("{}: 'domains' must list at least one domain", path));
    }
    for (const auto& d : domains) {
      core::DomainSpec spec;
      spec.name = d["name"].as<std::string>("");
      const auto file = d["file"].as<std::string>("");
      if (spec.name.empty() || file.empty()) {
        return std::unexpected(fmt::format("{}: every domain needs 'name' and 'file'", path));
      }
      spec.file = std::filesystem::path(file).is_absolute() ? file : (base / file).string();
      for (const auto& kv : d["roles"]) {
        auto role = core::parse_role(kv.second.as<std::string>());
        if (!role) {
          return std::unexpected(fmt::format("{}: domain {}: action {}: {}", path, spec.name,
                                             kv.first.as<std::string>(), role.error()));
        }
        spec.roles[kv.first.as<std::string>()] = *role;
      }
      if (const auto g = d["geometry"]) {
        // The geometric oracle of the stacking world (server/core/geometric_oracle.h): one
        // robot model loaded here, shared read-only by the oracles of concurrent requests.
        const auto urdf = g["robot"].as<std::string>("");
        if (urdf.empty()) {
          return std::unexpected(
              fmt::format("{}: domain {}: geometry needs 'robot' (a URDF file)", path, spec.name));
        }
        auto robot = core::GeometricRobot::load(
            std::filesystem::path(urdf).is_absolute() ? urdf : (base / urdf).string());
        if (!robot) {
          return std::unexpected(
              fmt::format("{}: domain {}: geometry: {}", path, spec.name, robot.error()));
        }
        spec.oracle = [robot = *robot](const knowledge::Task& task,
                                       const knowledge::ast::Problem& problem) {
          return core::make_stacking_oracle(robot, task, problem);
        };
      }
      if (const auto w = d["world_facts"]) {
        spec.object_at = w["object_at"].as<std::string>("");
        spec.object_at_within = w["within"].as<double>(0.05);
        spec.held = w["held"].as<std::string>("");
        spec.hand_empty = w["hand_empty"].as<std::string>("");
        if (spec.object_at.empty() || !(spec.object_at_within > 0)) {
          return std::unexpected(fmt::format(
              "{}: domain {}: world_facts needs 'object_at' (a relation) and 'within' > 0 (m)",
              path, spec.name));
        }
      }
      if (const auto standing = d["standing_problem"]) {
        const auto f = standing.as<std::string>();
        spec.standing_problem_file =
            std::filesystem::path(f).is_absolute() ? f : (base / f).string();
        auto text = knowledge::read_text_file(spec.standing_problem_file);
        if (!text) {
          return std::unexpected(fmt::format("{}: domain {}: standing_problem: {}", path, spec.name,
                                             text.error().to_string()));
        }
        spec.standing_problem = std::move(*text);
      }
      out.core.domains.push_back(std::move(spec));
    }
  } catch (const YAML::Exception& e) {
    return std::unexpected(fmt::format("{}: {}", path, e.what()));
  }
  return out;
}

}  // namespace kvp::server
