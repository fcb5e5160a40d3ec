#include "server/shell/config.h"

#include <algorithm>
#include <filesystem>
#include <string_view>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "geometry/util/strict_yaml.h"
#include "knowledge/parser.h"
#include "server/core/geometric_oracle.h"
#include "server/shell/supervision_config.h"

namespace kvp::server {
namespace {

// The keys each section of server.yaml allows (format: config.h). A new key is one line in its
// section's table here plus the line that reads it below; anything else is an error naming the
// file, line and column, the closest allowed key and the list.
constexpr std::string_view kTopKeys[] = {
    "dds",           "workers", "default_time_limit", "max_replans", "instances_kept",
    "finished_kept", "journal", "world_sources",      "robots",      "domains",
    "supervision",   "standby",
};
constexpr std::string_view kStandbyKeys[] = {"lease", "claim_after", "priority", "announce_period"};
constexpr std::string_view kDdsKeys[] = {"domain_id", "config"};
constexpr std::string_view kDomainKeys[] = {
    "name", "file", "roles", "geometry", "standing_problem", "world_facts"};
constexpr std::string_view kGeometryKeys[] = {"robot"};
constexpr std::string_view kWorldFactsKeys[] = {"object_at", "within", "held", "hand_empty"};

using util::fail;
using util::value;
using util::value_or;

std::string relative_to(const std::filesystem::path& base, const std::string& file) {
  return std::filesystem::path(file).is_absolute() ? file : (base / file).string();
}

core::DomainSpec read_domain(const YAML::Node& d, const std::filesystem::path& base) {
  util::check_keys(d, kDomainKeys, "a domain");
  core::DomainSpec spec;
  spec.name = util::required<std::string>(d, "name", "a domain");
  const auto file = util::required<std::string>(d, "file", "domain " + spec.name);
  if (spec.name.empty() || file.empty()) fail(d, "every domain needs 'name' and 'file'");
  spec.file = relative_to(base, file);
  if (const YAML::Node roles = d["roles"]) {
    if (!roles.IsMap()) fail(roles, fmt::format("domain {}: roles: expected a map", spec.name));
    for (const auto& kv : roles) {
      const auto action = value<std::string>(kv.first, "roles");
      auto role = core::parse_role(value<std::string>(kv.second, "roles." + action));
      if (!role) {
        fail(kv.second, fmt::format("domain {}: action {}: {}", spec.name, action, role.error()));
      }
      spec.roles[action] = *role;
    }
  }
  if (const YAML::Node g = d["geometry"]) {
    util::check_keys(g, kGeometryKeys, fmt::format("domain {}: geometry", spec.name));
    // The geometric oracle of the stacking world (server/core/geometric_oracle.h): one robot
    // model loaded here, shared read-only by the oracles of concurrent requests.
    const auto urdf = value_or<std::string>(g, "robot", "");
    if (urdf.empty()) {
      fail(g, fmt::format("domain {}: geometry needs 'robot' (a URDF file)", spec.name));
    }
    auto robot = core::GeometricRobot::load(relative_to(base, urdf));
    if (!robot) fail(g["robot"], fmt::format("domain {}: geometry: {}", spec.name, robot.error()));
    spec.oracle = [robot = *robot](const knowledge::Task& task,
                                   const knowledge::ast::Problem& problem) {
      return core::make_stacking_oracle(robot, task, problem);
    };
  }
  if (const YAML::Node w = d["world_facts"]) {
    util::check_keys(w, kWorldFactsKeys, fmt::format("domain {}: world_facts", spec.name));
    spec.object_at = value_or<std::string>(w, "object_at", "");
    spec.object_at_within = value_or<double>(w, "within", 0.05);
    spec.held = value_or<std::string>(w, "held", "");
    spec.hand_empty = value_or<std::string>(w, "hand_empty", "");
    if (spec.object_at.empty() || !(spec.object_at_within > 0)) {
      fail(w, fmt::format("domain {}: world_facts needs 'object_at' (a relation) and 'within' "
                          "> 0 (m)",
                          spec.name));
    }
  }
  if (const YAML::Node standing = d["standing_problem"]) {
    spec.standing_problem_file =
        relative_to(base, value<std::string>(standing, "standing_problem"));
    auto text = knowledge::read_text_file(spec.standing_problem_file);
    if (!text) {
      fail(standing,
           fmt::format("domain {}: standing_problem: {}", spec.name, text.error().to_string()));
    }
    spec.standing_problem = std::move(*text);
  }
  return spec;
}

FullConfig read_config(const YAML::Node& root, const std::filesystem::path& base) {
  util::check_keys(root, kTopKeys, "the top level");
  FullConfig out;
  if (const YAML::Node dds = root["dds"]) {
    util::check_keys(dds, kDdsKeys, "dds");
    out.server.dds.domain_id = value_or<uint32_t>(dds, "domain_id", 0);
    out.server.dds.config = value_or<std::string>(dds, "config", "");
  }
  out.server.workers = value_or<size_t>(root, "workers", 2);
  out.server.instances_kept = std::max<size_t>(1, value_or<size_t>(root, "instances_kept", 200));
  out.server.engine.finished_kept = value_or<size_t>(root, "finished_kept", 1000);
  // Relative to the working directory, not to the configuration (which may be read-only).
  out.server.journal = value_or<std::string>(root, "journal", "");
  out.core.default_time_limit = value_or<double>(root, "default_time_limit", 10.0);
  out.server.engine.default_max_replans = value_or<uint32_t>(root, "max_replans", 3);
  if (root["world_sources"]) {
    out.server.world_sources =
        value<std::vector<std::string>>(root["world_sources"], "world_sources");
  }
  if (const YAML::Node sb = root["standby"]) {
    util::check_keys(sb, kStandbyKeys, "standby");
    auto& c = out.server.standby;
    c.lease = value_or<double>(sb, "lease", c.lease);
    c.claim_after = value_or<double>(sb, "claim_after", c.claim_after);
    c.priority = value_or<int32_t>(sb, "priority", c.priority);
    c.announce_period = value_or<double>(sb, "announce_period", c.announce_period);
    if (!(c.lease > 0) || !(c.announce_period > 0) || !(c.announce_period < c.lease) ||
        !(c.claim_after >= 0)) {
      fail(sb,
           "standby: lease and announce_period must be > 0 with announce_period < lease, "
           "and claim_after >= 0 (seconds)");
    }
  }
  if (root["robots"]) out.server.robots = value<std::vector<std::string>>(root["robots"], "robots");
  const YAML::Node domains = root["domains"];
  if (!domains || !domains.IsSequence() || domains.size() == 0) {
    fail(domains ? domains : root, "'domains' must list at least one domain");
  }
  for (const auto& d : domains) out.core.domains.push_back(read_domain(d, base));
  return out;
}

}  // namespace

std::expected<FullConfig, std::string> load_config(const std::string& path) {
  try {
    if (!std::filesystem::is_regular_file(path)) {
      return std::unexpected(fmt::format("{}: no such configuration file", path));
    }
    const YAML::Node root = YAML::LoadFile(path);
    auto out = read_config(root, std::filesystem::path(path).parent_path());
    // The supervision section checks its own keys (shell/supervision_config.h).
    if (const YAML::Node sup = root["supervision"]) {
      if (auto ok = parse_supervision(sup, path, out.server.engine); !ok) {
        return std::unexpected(ok.error());
      }
    }
    return out;
  } catch (const util::YamlError& e) {
    return std::unexpected(util::located(path, e));
  } catch (const YAML::Exception& e) {
    return std::unexpected(util::located(path, e));
  }
}

}  // namespace kvp::server
