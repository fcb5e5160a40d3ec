// kvp-web: live plan monitoring in a browser (client/README.md, "kvp-web").
#include <signal.h>

#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "client/client.h"
#include "client/web/dds_monitor.h"
#include "client/web/http_server.h"
#include "kvp/version.h"

using namespace kvp::client;

int main(int argc, char** argv) {
  CLI::App app{"kvp-web: a browser view of a KVP fleet, its requests and their plans"};
  uint32_t domain_id = 0;
  if (const char* d = std::getenv("KVP_DOMAIN_ID")) domain_id = static_cast<uint32_t>(std::atoi(d));
  std::string dds_config, scene, log_level = "info";
  web::HttpOptions http;
  bool allow_cancel = false;
  app.add_option("--domain-id", domain_id, "DDS domain id (default $KVP_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 230));
  app.add_option("--dds-config", dds_config,
                 "Cyclone configuration (default $KVP_DDS_CONFIG, else loopback)");
  app.add_option("--host", http.host,
                 "address to listen on (default 127.0.0.1: this machine only)");
  app.add_option("--port", http.port, "TCP port (default 8080; 0: any free port)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--threads", http.threads, "HTTP threads (each open page holds one; default 32)")
      ->check(CLI::Range(2, 256));
  app.add_option("--scene", http.scene_file, "a glTF binary (.glb, as kvp-scene writes) to show");
  app.add_flag("--allow-cancel", allow_cancel,
               "let the page cancel requests (otherwise kvp-web writes nothing on DDS)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  app.set_version_flag("--version", "kvp-web " KVP_VERSION);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));

  // Signals are taken by sigwait below: block them before any thread starts.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  web::FleetModel model;
  web::SvgCache svgs(
      [&model](const std::string& id, uint32_t rev) { return model.held_plan(id, rev); },
      64u << 20);
  auto monitor = web::DdsMonitor::create(
      {.domain_id = domain_id, .dds_config = dds_config}, model,
      [&svgs](const std::string& id, uint32_t rev) { svgs.prefetch(id, rev); });
  if (!monitor) {
    fmt::print(stderr, "kvp-web: {}\n", monitor.error().message);
    return 7;
  }
  std::unique_ptr<Client> canceler;
  if (allow_cancel) {
    auto c =
        Client::create({.domain_id = domain_id, .dds_config = dds_config, .client_id = "kvp-web"});
    if (!c) {
      fmt::print(stderr, "kvp-web: {}\n", c.error().message);
      return 7;
    }
    canceler = std::move(*c);
    http.cancel = [&canceler](const std::string& id, const std::string& reason) {
      return canceler->cancel(id, reason);
    };
  }
  auto server = web::HttpServer::start(http, model, svgs);
  if (!server) {
    fmt::print(stderr, "kvp-web: {}\n", server.error().message);
    return 2;
  }
  fmt::print("kvp-web: http://{}:{}/ (DDS domain {}{})\n", http.host, (*server)->port(), domain_id,
             allow_cancel ? ", cancel allowed" : ", monitor only");
  std::fflush(stdout);
  int sig = 0;
  sigwait(&signals, &sig);
  (*server)->stop();
  return 0;
}
