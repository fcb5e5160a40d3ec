// Fleet load benchmark (issue 14): R robots (one kvp-agent process per robot, arm + force), the
// simulator, the server and the benchmark's client on one DDS domain; N plan-and-execute
// requests naming no robot, spread by the server's dispatcher. Requests go in waves of C (the
// containers, default 2 per robot, so each robot has a queue): wave w moves every container
// from `source` to `target` (w even) or back, so a container is never in two live requests and
// the world stays at C objects (every agent reads every truth update). Prints how long
// the agents took to become visible, how many requests SUCCEEDED, the steps started twice (the
// agents' execution logs), requests per second, and every process's VmRSS at start and end.
//
//   nice -n 10 build/tests/bench/fleet/kvp_fleet_bench --robots 50 --requests 500
//
// --kill-active-after N starts a second kvp-server (a standby) and SIGKILLs the active one after
// N requests have ended; the standby takes the running requests over (server/README.md,
// "Standby servers"). Off by default.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <numeric>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "file_text.h"
#include "idl/msg/names.h"
#include "robot_fleet.h"

using namespace kvp;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

std::map<std::string, long> rss_now(test::RobotFleet& fleet) {
  std::map<std::string, long> out;
  for (const auto& [label, pid] : fleet.processes()) {
    if (auto kib = test::rss_kib(pid)) out[label] = *kib;
  }
  if (auto self = test::rss_kib(getpid())) out["bench client"] = *self;
  return out;
}

struct Spread {
  long min = 0, median = 0, max = 0, total = 0;
  size_t n = 0;
};

Spread spread(std::vector<long> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = v[v.size() / 2];
  s.total = std::accumulate(v.begin(), v.end(), 0L);
  s.n = v.size();
  return s;
}

double mib(long kib) { return kib / 1024.0; }

// Lines of `text` holding `a` and then `b`.
size_t count_lines(const std::string& text, const std::string& a, const std::string& b) {
  size_t n = 0, at = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + at, end - at);
    const size_t i = line.find(a);
    n += i != std::string_view::npos && line.find(b, i + a.size()) != std::string_view::npos;
    at = end + 1;
  }
  return n;
}

// A failed request is rare and its cause is in the logs the fleet deletes on exit: the servers'
// output and every agent's execution log (the steps it started, in order).
void keep_failure_logs(test::RobotFleet& fleet, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  for (size_t i = 0; i < 2; ++i) {
    if (auto* server = fleet.server(i)) {
      test::write_file(fs::path(dir) / fmt::format("server{}.log", i + 1), server->output());
    }
  }
  for (const auto& entry : fs::directory_iterator(fleet.dir(), ec)) {
    if (entry.path().extension() == ".jsonl") {
      fs::copy_file(entry.path(), fs::path(dir) / entry.path().filename(),
                    fs::copy_options::overwrite_existing, ec);
    }
  }
  std::fprintf(stderr, "failure: servers' and agents' logs kept in %s\n", dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"KVP fleet load benchmark"};
  int robots = 50, requests = 500, containers = 0, kill_after = 0, max_index = 0;
  uint32_t domain = 215;
  double speed = 200;
  int timeout_s = 1800;
  int stall_s = 120;
  std::string stall_dump = "fleet-bench-stall.log";
  std::string failure_dir = "fleet-bench-failure";
  app.add_option("--robots", robots, "robots (one agent process each)")->capture_default_str();
  app.add_option("--requests", requests, "execute requests")->capture_default_str();
  app.add_option("--containers", containers,
                 "containers, the requests of one wave (0: 2 per robot, at most --requests)");
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--speed", speed, "simulated seconds per second")->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds for the whole run")->capture_default_str();
  app.add_option("--stall", stall_s,
                 "seconds without a request ending after which the run stops as stalled, the "
                 "servers' logs written to --stall-dump")
      ->capture_default_str();
  app.add_option("--stall-dump", stall_dump, "file for the servers' logs of a stalled run")
      ->capture_default_str();
  app.add_option("--failure-dir", failure_dir,
                 "directory for the servers' logs and the agents' execution logs when a request "
                 "fails")
      ->capture_default_str();
  app.add_option("--max-participant-index", max_index,
                 "Discovery/MaxAutoParticipantIndex for every process (0: the default, 119)");
  app.add_option("--kill-active-after", kill_after,
                 "start a standby kvp-server and SIGKILL the first after this many requests "
                 "ended (0: off)");
  CLI11_PARSE(app, argc, argv);
  if (containers <= 0) containers = std::min(requests, 2 * robots);

  test::RobotFleet fleet({.domain = domain,
                          .robots = robots,
                          .containers = containers,
                          .speed = speed,
                          .servers = kill_after > 0 ? 2 : 1,
                          .max_participant_index = max_index});
  const auto t_start = Clock::now();
  if (!fleet.start(std::chrono::seconds(300))) {
    std::fprintf(stderr, "the fleet did not come up (agents visible: %zu of %d)\n",
                 fleet.visible_agents().size(), robots * 2);
    return 1;
  }
  const double up_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  std::this_thread::sleep_for(2s);  // let discovery settle before the start figures
  const auto rss_start = rss_now(fleet);

  std::mutex m;
  std::map<std::string, std::string> robot_of;  // request -> robot of its last status
  size_t queued_statuses = 0;
  std::map<msg::RequestState, int> states;
  int ended = 0;
  bool killed = false;
  int killed_index = 0;  // the server SIGKILLed (the active one)
  const auto t0 = Clock::now();
  for (int first = 1; first <= requests; first += containers) {
    const int wave = (first - 1) / containers;
    const int last = std::min(requests, first + containers - 1);
    std::vector<client::RequestHandle> live;
    for (int i = first; i <= last; ++i) {
      client::Callbacks cb;
      cb.on_status = [&](const msg::ExecutionStatus& s) {
        std::lock_guard lock(m);
        if (!s.robot_id.empty()) robot_of[s.request_id] = s.robot_id;
        if (s.queue_position > 0) queued_statuses += 1;
      };
      client::Timeouts t;
      t.answer = std::chrono::seconds(timeout_s);
      t.total = std::chrono::seconds(timeout_s);
      auto h = fleet.client().request(
          fleet.request(fmt::format("load-{}", i), i - first + 1, wave % 2 == 1), std::move(cb), t);
      if (!h) {
        std::fprintf(stderr, "request %d: %s\n", i, h.error().message.c_str());
        return 1;
      }
      live.push_back(std::move(*h));
    }
    // Results in completion order (the kill counts ended requests): poll the wave's handles.
    std::vector<bool> done(live.size(), false);
    auto last_end = Clock::now();
    for (size_t left = live.size(); left > 0;) {
      if (Clock::now() - last_end > std::chrono::seconds(stall_s)) {
        std::string dump;
        for (size_t i = 0; i < 2; ++i) {
          if (auto* server = fleet.server(i)) {
            dump += fmt::format("==== server {}\n{}\n", i, server->output());
          }
        }
        test::write_file(stall_dump, dump);
        std::fprintf(stderr, "stalled: %zu requests of wave %d did not end in %d s; logs in %s\n",
                     left, wave + 1, stall_s, stall_dump.c_str());
        return 1;
      }
      for (size_t i = 0; i < live.size(); ++i) {
        if (done[i] || live[i].result().wait_for(0s) != std::future_status::ready) continue;
        done[i] = true;
        left -= 1;
        ended += 1;
        last_end = Clock::now();
        const auto o = live[i].result().get();
        states[o ? o->state : msg::RequestState::kAborted] += 1;
        if (!o || !o->succeeded()) {
          std::fprintf(stderr, "%s: %s\n", live[i].request_id().c_str(),
                       o ? o->reason.c_str() : o.error().message.c_str());
        }
      }
      if (kill_after > 0 && !killed && ended >= kill_after) {
        std::fprintf(stderr, "SIGKILL of the active server after %d requests\n", ended);
        // The active one of the two (the servers choose it themselves).
        auto* second = fleet.server(1);
        killed_index = second && second->output().find("active (epoch") != std::string::npos &&
                               second->output().find("stepping down") == std::string::npos
                           ? 1
                           : 0;
        fleet.kill_server(killed_index);
        killed = true;
      }
      std::this_thread::sleep_for(20ms);
    }
    // A wave's failures leave containers where the next wave does not expect them.
    if (states[msg::RequestState::kSucceeded] != ended) {
      keep_failure_logs(fleet, failure_dir);
      break;
    }
  }
  const double run_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto rss_end = rss_now(fleet);
  const auto steps = fleet.started_steps();
  const auto twice = fleet.repeated_executions();
  std::map<std::string, int> per_robot;
  for (const auto& [req, robot] : robot_of) per_robot[robot] += 1;
  std::vector<long> load;
  for (const auto& [robot, n] : per_robot) load.push_back(n);
  const auto spread_load = spread(load);

  fmt::print(
      "fleet: {} robots ({} agents in {} processes), {} requests in waves of {}, speed {}, "
      "domain {}\n",
      robots, robots * 2, robots, requests, containers, speed, domain);
  fmt::print("| figure | value |\n|---|---|\n");
  fmt::print("| agents visible after spawn | {:.1f} s (fleet up: {:.1f} s) |\n",
             fleet.agents_visible_after(), up_s);
  fmt::print("| SUCCEEDED | {} / {} |\n", states[msg::RequestState::kSucceeded], requests);
  for (const auto& [state, n] : states) {
    if (state != msg::RequestState::kSucceeded) {
      fmt::print("| {} | {} |\n", msg::to_string(state), n);
    }
  }
  fmt::print("| steps started | {} |\n", steps.size());
  fmt::print("| steps started twice (same server run) | {} |\n", twice.size());
  // Across server runs: what a takeover must not do (the standby re-running a step).
  std::map<std::tuple<std::string, uint32_t, uint32_t>, int> across;
  for (const auto& st : steps) across[{st.request_id, st.revision, st.step_id}] += 1;
  const auto across_twice =
      std::count_if(across.begin(), across.end(), [](const auto& e) { return e.second > 1; });
  fmt::print("| (request, revision, step) started more than once, any server run | {} |\n",
             across_twice);
  // False losses (a stalled server sees every lease expire at once) and how they ended.
  size_t lost = 0, back = 0;
  for (size_t i = 0; i < 2; ++i) {
    if (auto* server = fleet.server(i)) {
      lost += count_lines(server->output(), ": agent ", " lost during step ");
      back += count_lines(server->output(), ": agent ", " is back");
    }
  }
  fmt::print("| agents lost during a step / back within lost_agent_wait | {} / {} |\n", lost, back);
  fmt::print("| wall time, first request sent to last ended | {:.1f} s |\n", run_s);
  fmt::print("| requests/s | {:.2f} |\n", ended / run_s);
  fmt::print("| robots used / requests per robot (min/median/max) | {} / {}/{}/{} |\n",
             per_robot.size(), spread_load.min, spread_load.median, spread_load.max);
  fmt::print("| statuses with a queue position | {} |\n", queued_statuses);
  if (kill_after > 0) {
    fmt::print("| active server SIGKILLed after | {} requests |\n", kill_after);
    // The standby's own measure: from the active server seen gone to the requests resumed.
    std::string took = "no takeover logged";
    if (auto* standby = fleet.server(1 - killed_index)) {
      const auto log = standby->output();
      const auto at = log.find("took over ");
      if (at != std::string::npos) took = log.substr(at, log.find('\n', at) - at);
    }
    fmt::print("| standby | {} |\n", took);
    // Steps that failed, or were sent again, after the takeover: what resuming could not
    // settle by asking the agents.
    if (auto* standby = fleet.server(1 - killed_index)) {
      const auto log = standby->output();
      size_t at = log.find("took over ");
      size_t failed = 0, resent = 0;
      std::string first;
      while (at != std::string::npos && at < log.size()) {
        const size_t end = log.find('\n', at);
        const std::string line = log.substr(at, end == std::string::npos ? end : end - at);
        const bool f = line.find(" failed: ") != std::string::npos ||
                       line.find(" rejected: ") != std::string::npos;
        const bool r = line.find("sending it again") != std::string::npos;
        failed += f;
        resent += r;
        if ((f || r) && first.empty()) first = line;
        at = end == std::string::npos ? end : end + 1;
      }
      fmt::print("| steps failed / sent again after the takeover | {} / {}{} |\n", failed, resent,
                 first.empty() ? "" : " (first: " + first + ")");
    }
  }
  fmt::print("\n| process | VmRSS start (MiB) | VmRSS end (MiB) |\n|---|---|---|\n");
  std::vector<long> agents_start, agents_end;
  for (const auto& [label, kib] : rss_start) {
    if (label.starts_with("agent ")) {
      agents_start.push_back(kib);
      if (rss_end.contains(label)) agents_end.push_back(rss_end.at(label));
      continue;
    }
    fmt::print("| {} | {:.1f} | {} |\n", label, mib(kib),
               rss_end.contains(label) ? fmt::format("{:.1f}", mib(rss_end.at(label))) : "gone");
  }
  const auto a0 = spread(agents_start), a1 = spread(agents_end);
  fmt::print(
      "| agents ({}), min / median / max | {:.1f} / {:.1f} / {:.1f} | {:.1f} / {:.1f} / "
      "{:.1f} |\n",
      a0.n, mib(a0.min), mib(a0.median), mib(a0.max), mib(a1.min), mib(a1.median), mib(a1.max));
  fmt::print("| agents, total | {:.1f} | {:.1f} |\n", mib(a0.total), mib(a1.total));
  for (const auto& t : twice) std::fprintf(stderr, "twice: %s\n", t.c_str());
  const bool ok =
      states[msg::RequestState::kSucceeded] == requests && twice.empty() && across_twice == 0;
  return ok ? 0 : 1;
}
