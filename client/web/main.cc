// kvp-web: live plan monitoring in a browser (client/README.md, "kvp-web").
#include <malloc.h>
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
  web::ModelLimits limits;
  size_t svg_cache_mib = 64;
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
  // The memory bounds (client/README.md, "kvp-web"): what kvp-web holds at most, whatever runs.
  app.add_option("--max-requests", limits.max_requests,
                 "requests held (finished ones forgotten first, oldest first; default 1024)")
      ->check(CLI::Range(1, 1 << 20));
  app.add_option("--max-plans", limits.max_requests_with_plans,
                 "requests whose plans are held (the newest; default 64)")
      ->check(CLI::Range(1, 1 << 16));
  app.add_option("--max-revisions", limits.max_revisions,
                 "plan revisions held per request (the newest; default 16)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--svg-cache-mib", svg_cache_mib,
                 "MiB of rendered SVGs kept (least recently used out first; default 64)")
      ->check(CLI::Range(1, 1 << 16));
  app.add_option("--svg-max-nodes", http.svg_max_nodes,
                 "plans of more nodes are not drawn in the page (it offers the SVG as a "
                 "download instead; default 3000)")
      ->check(CLI::Range(1, 1 << 20));
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  app.set_version_flag("--version", "kvp-web " KVP_VERSION);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));

  // Two malloc arenas, not one per thread that allocates (the DDS thread, the SVG thread, up to
  // --threads HTTP threads): what the bounds evict is reused instead of left free in an arena
  // no thread comes back to (10 minutes of churn: RSS 4 MiB lower and its drift after the
  // bounds filled 2.9 MiB, not 4.3; tests/bench/README.md, "web"). kvp-web's threads mostly
  // wait; they hardly contend for the allocator.
  mallopt(M_ARENA_MAX, 2);

  // Signals are taken by sigwait below: block them before any thread starts.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  web::FleetModel model(limits);
  web::SvgCache svgs(
      [&model](const std::string& id, uint32_t rev) { return model.held_plan(id, rev); },
      svg_cache_mib << 20);
  auto monitor =
      web::DdsMonitor::create({.domain_id = domain_id, .dds_config = dds_config}, model,
                              [&svgs, &model, &http](const std::string& id, uint32_t rev) {
                                // Not the ones the page will not draw: they are rendered when
                                // downloaded.
                                const auto held = model.held_plan(id, rev);
                                if (held.plan && held.plan->nodes.size() <= http.svg_max_nodes)
                                  svgs.prefetch(id, rev);
                              });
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
  // Until a signal: every 10 s, give the heap's free memory back to the system. What the bounds
  // evict (requests, plans, SVGs of a MiB each) is freed to glibc's arenas, which keep it
  // (each HTTP and DDS thread has its own), so RSS stayed at its peak; malloc_trim returns the
  // free pages (tests/bench/README.md, "web": the memory runs).
  const timespec period{10, 0};
  while (sigtimedwait(&signals, nullptr, &period) < 0) malloc_trim(0);
  (*server)->stop();
  return 0;
}
