#include "server/shell/config.h"

#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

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
    out.server.instances_kept = root["instances_kept"].as<size_t>(1000);
    out.server.engine.finished_kept = out.server.instances_kept;
    out.core.default_time_limit = root["default_time_limit"].as<double>(10.0);
    out.server.engine.default_max_replans = root["max_replans"].as<uint32_t>(3);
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
      out.core.domains.push_back(std::move(spec));
    }
  } catch (const YAML::Exception& e) {
    return std::unexpected(fmt::format("{}: {}", path, e.what()));
  }
  return out;
}

}  // namespace kvp::server
