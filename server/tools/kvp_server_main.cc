// kvp-server: the planning server over DDS.
//   kvp-server --config deploy/server.yaml [--domain-id N] [--dds-config FILE] [--journal FILE]
// Runs until SIGINT/SIGTERM; active requests then end ABORTED.

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "kvp/version.h"
#include "server/shell/config.h"
#include "server/shell/core_planner.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
std::atomic<int> g_partition{0};  // lock-free: set from a signal handler
void on_partition_signal(int) { g_partition.store(1); }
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
  std::string partition;
  app.add_option("--test-partition", partition,
                 "fault injection for tests: SECONDS:deaf|mute|both cuts this server off the "
                 "network (Cyclone's deaf/mute) for SECONDS s each time it receives SIGUSR1")
      ->group("");  // not for deployments: hidden from --help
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
  double cut_for = 0;
  bool deaf = false, mute = false;
  if (!partition.empty()) {
    char how[8] = {};
    if (std::sscanf(partition.c_str(), "%lf:%7s", &cut_for, how) != 2 || cut_for <= 0) {
      spdlog::error("--test-partition: expected SECONDS:deaf|mute|both, got '{}'", partition);
      return 2;
    }
    deaf = std::strcmp(how, "deaf") == 0 || std::strcmp(how, "both") == 0;
    mute = std::strcmp(how, "mute") == 0 || std::strcmp(how, "both") == 0;
    std::signal(SIGUSR1, on_partition_signal);
  }
  (*server)->start();
  std::printf("kvp-server: up (DDS domain %u)\n", config->server.dds.domain_id);
  std::fflush(stdout);
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (g_partition.exchange(0) != 0) {  // SIGUSR1 with --test-partition
      spdlog::warn("test partition: {}{} for {:.1f} s", deaf ? "deaf" : "", mute ? " mute" : "",
                   cut_for);
      (*server)->set_deafmute(deaf, mute, cut_for);
    }
  }
  (*server)->stop();
  std::printf("kvp-server: stopped\n");
  return 0;
}
