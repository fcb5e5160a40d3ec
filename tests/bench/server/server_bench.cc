// Server throughput and overhead over real DDS: a kvp-server process, N client threads (each its
// own participant, as separate applications would be) sending M plan-only requests each.
// Prints: requests answered / lost, plan-request overhead (request written -> plan received,
// minus the planning time the server reports) p50/p90/p99/max, and the server's resident
// memory after each tenth of the requests (flat means no per-request leak).
//
//   kvp_server_bench [clients=10] [requests_per_client=100] [domain_id=120]
// KVP_BENCH_SERVER_CONFIG selects another server configuration (default deploy/server.yaml);
// KVP_BENCH_SERVER_PREFIX runs the server under a tool, e.g. "heaptrack -o /tmp/server".
// KVP_BENCH_SECURITY_DIR=DIR runs secured: a deployment of deploy/security/make-deployment.sh
// with --client bench; the server as identity "server", the clients as "client-bench".

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "client/client.h"
#include "process.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with("VmRSS:")) return std::stol(line.substr(6));
  }
  return -1;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  const int clients = argc > 1 ? std::stoi(argv[1]) : 10;
  const int per_client = argc > 2 ? std::stoi(argv[2]) : 100;
  const uint32_t domain = argc > 3 ? static_cast<uint32_t>(std::stoul(argv[3])) : 120;
  const std::string deploy = KVP_DEPLOY_DIR;
  const std::string problem = read(deploy + "/domains/problems/force-02.kvp");

  std::vector<std::string> command;
  if (const char* prefix = std::getenv("KVP_BENCH_SERVER_PREFIX")) {
    std::istringstream words(prefix);
    for (std::string w; words >> w;) command.push_back(w);
  }
  const char* config = std::getenv("KVP_BENCH_SERVER_CONFIG");
  command.insert(command.end(),
                 {KVP_SERVER_BIN, "--config", config ? config : deploy + "/server.yaml",
                  "--domain-id", std::to_string(domain)});
  const char* security = std::getenv("KVP_BENCH_SECURITY_DIR");
  std::string client_config;
  if (security != nullptr && *security != '\0') {
    command.insert(command.end(), {"--dds-config", std::string(security) + "/server.xml"});
    setenv("KVP_SECURITY_IDENTITIES", (std::string(security) + "/identities.txt").c_str(), 1);
    client_config = "file://" + std::string(security) + "/client-bench.xml";
  }
  auto server = test::ChildProcess::spawn(command);
  if (!server || !server->wait_for_line("up", 20s)) {
    fmt::print(stderr, "kvp-server did not start\n");
    return 1;
  }
  std::vector<std::unique_ptr<client::Client>> cs;
  for (int c = 0; c < clients; ++c) {
    auto made = client::Client::create(
        {.domain_id = domain, .dds_config = client_config, .client_id = fmt::format("bench{}", c)});
    if (!made || !(*made)->wait_for_server(20s)) {
      fmt::print(stderr, "client {} could not reach the server\n", c);
      return 1;
    }
    cs.push_back(std::move(*made));
  }

  const int total = clients * per_client;
  std::mutex mutex;
  std::vector<double> overhead_ms;
  // (requests done, server RSS KiB, this process's RSS KiB: the clients')
  std::vector<std::tuple<int, long, long>> memory;
  std::atomic<int> answered{0}, succeeded{0}, errors{0};
  memory.push_back({0, rss_kib(server->pid()), rss_kib(getpid())});
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      for (int i = 0; i < per_client; ++i) {
        msg::PlanRequest r;
        r.request_id = fmt::format("bench{}/{}", c, i);
        r.domain = "force_sensing";
        r.problem = problem;
        r.options.mode = msg::Mode::kPlanOnly;
        const auto sent = std::chrono::steady_clock::now();
        std::chrono::steady_clock::time_point planned{};
        client::Callbacks cb;
        cb.on_plan = [&planned](const msg::Plan&) { planned = std::chrono::steady_clock::now(); };
        client::Timeouts t;
        t.answer = 30s;
        t.total = 60s;
        auto handle = cs[c]->request(r, cb, t);
        if (!handle) {
          errors++;
          continue;
        }
        auto outcome = handle->result().get();
        if (!outcome) {
          errors++;
          continue;
        }
        const int done = ++answered;
        if (outcome->succeeded()) succeeded++;
        std::lock_guard lock(mutex);
        if (outcome->plan && planned.time_since_epoch().count() != 0) {
          overhead_ms.push_back(std::chrono::duration<double, std::milli>(planned - sent).count() -
                                outcome->plan->planning_time * 1e3);
        }
        if (done % std::max(1, total / 10) == 0) {
          memory.push_back({done, rss_kib(server->pid()), rss_kib(getpid())});
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  fmt::print(
      "## kvp-server: {} clients x {} plan-only requests (force_sensing, 2 containers){}\n\n",
      clients, per_client, client_config.empty() ? "" : ", DDS Security");
  fmt::print("| requests | answered | succeeded | lost/errors | wall s | requests/s |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  fmt::print("| {} | {} | {} | {} | {:.2f} | {:.0f} |\n\n", total, answered.load(),
             succeeded.load(), errors.load(), wall, answered.load() / wall);
  fmt::print(
      "Plan-request overhead (request written -> plan received, minus planning time), ms:\n\n");
  fmt::print("| p50 | p90 | p99 | max |\n|---|---|---|---|\n");
  fmt::print("| {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n\n", percentile(overhead_ms, 0.5),
             percentile(overhead_ms, 0.9), percentile(overhead_ms, 0.99),
             percentile(overhead_ms, 1.0));
  fmt::print(
      "Resident memory (KiB) as requests complete:\n\n| requests done | server RSS KiB | "
      "clients' process RSS KiB |\n|---|---|---|\n");
  for (auto [done, server_kib, clients_kib] : memory) {
    fmt::print("| {} | {} | {} |\n", done, server_kib, clients_kib);
  }
  return answered.load() == total && errors.load() == 0 ? 0 : 1;
}
