#include "apps/common.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace kvp::drivers::apps {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--domain-id", o.domain_id, "DDS domain id (0..230)")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  app.add_option("--dds-config", o.dds_config,
                 "Cyclone DDS configuration: a file, file:// URI or XML (default: KVP's loopback "
                 "configuration)");
  app.add_option("--scenario", o.scenario, "scenario YAML file (deploy/scenarios/*.yaml)");
  app.add_option("--speed", o.speed, "simulated seconds per wall-clock second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, off")
      ->capture_default_str();
}

void setup_logging(const std::string& name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(name);
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
}

dds::DomainConfig domain_config(const CommonOptions& o) {
  std::string config = o.dds_config;
  if (!config.empty() && config.front() != '<' && !config.starts_with("file://")) {
    config = "file://" + config;
  }
  return {.domain_id = o.domain_id, .config = config};
}

}  // namespace kvp::drivers::apps
