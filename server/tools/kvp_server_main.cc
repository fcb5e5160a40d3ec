// kvp-server: the planning server over DDS.
//   kvp-server --config deploy/server.yaml [--domain-id N] [--dds-config FILE] [--journal FILE]
// Runs until SIGINT/SIGTERM; active requests then end ABORTED.

#include <csignal>
#include <cstdio>
#include <thread>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "kvp/version.h"
#include "server/shell/config.h"
#include "server/shell/core_planner.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kvp-server: knowledge-level contingent planning over DDS"};
  // Required: without it the server would start with no domain and refuse every request.
  std::string config_path;
  int domain_id = -1;
  std::string dds_config;
  std::string journal;
  bool verbose = false;
  app.add_option("--config", config_path, "YAML configuration (e.g. deploy/server.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--domain-id", domain_id, "DDS domain id (overrides the configuration)");
  app.add_option("--dds-config", dds_config, "Cyclone DDS XML file (default: loopback)");
  app.add_option("--journal", journal,
                 "file that keeps finished and running requests across restarts (overrides the "
                 "configuration)");
  app.add_flag("-v,--verbose", verbose, "debug logging");
  app.set_version_flag("--version", "kvp-server " KVP_VERSION);
  CLI11_PARSE(app, argc, argv);
  if (verbose) spdlog::set_level(spdlog::level::debug);

  auto config = kvp::server::load_config(config_path);
  if (!config) {
    spdlog::error("{}", config.error());
    return 2;
  }
  if (domain_id >= 0) config->server.dds.domain_id = static_cast<uint32_t>(domain_id);
  if (!dds_config.empty()) config->server.dds.config = "file://" + dds_config;
  if (!journal.empty()) config->server.journal = journal;
  auto core = kvp::server::core::PlanningCore::create(config->core);
  if (!core) {
    spdlog::error("{}", core.error());
    return 2;
  }
  auto planner = std::make_shared<kvp::server::CorePlanner>(
      std::make_shared<const kvp::server::core::PlanningCore>(std::move(*core)));
  auto server = kvp::server::Server::create(config->server, planner);
  if (!server) {
    spdlog::error("{}", server.error().message);
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  (*server)->start();
  std::printf("kvp-server: up (DDS domain %u)\n", config->server.dds.domain_id);
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  (*server)->stop();
  std::printf("kvp-server: stopped\n");
  return 0;
}
