// Step dispatch round trip: a StepCommand written to a real kvp-agent process (backend action
// of zero duration) until its STEP_SUCCEEDED arrives, p50/p99 over many round trips; and, in
// the same run on the same loopback configuration, ddsperf's raw round trip (ping/pong child
// processes on their own domain). Prints one table. With --security-dir DIR (a deployment of
// deploy/security/make-deployment.sh with --agent bench1:base), the KVP round trip is measured
// a second time in the same run with DDS Security on (the bench as identity "server", the
// agent as "agent-bench1-base", on --secure-domain-id).
//
//   kvp_bench_step_roundtrip --round-trips 2000 --ddsperf-seconds 10 [--security-dir DIR]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "process.h"

using namespace kvp;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  size_t n = 0;
  double p50 = 0, p99 = 0, max = 0;  // microseconds
};

Stats stats(std::vector<double> us) {
  Stats s;
  s.n = us.size();
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    return us[std::min(us.size() - 1, static_cast<size_t>(std::ceil(q * us.size())) - 1)];
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = us.back();
  return s;
}

struct KvpRun {
  std::vector<double> to_accepted, to_succeeded;  // microseconds
  std::string error;
};

// `security_dir` empty: the plain loopback configuration.
KvpRun run_kvp(uint32_t domain, int round_trips, int warmup, const std::string& security_dir) {
  KvpRun run;
  std::vector<std::string> argv = {
      KVP_AGENT_EXE, "--domain-id", std::to_string(domain), "--robot",     "bench1", "--role",
      "base",        "--scenario",  KVP_BENCH_SCENARIO,     "--log-level", "warn"};
  std::string config;
  if (!security_dir.empty()) {
    argv.insert(argv.end(), {"--dds-config", security_dir + "/agent-bench1-base.xml"});
    config = "file://" + security_dir + "/server.xml";
  }
  auto agent = test::ChildProcess::spawn(argv);
  if (!agent || !agent->wait_for_line("kvp-agent ready", 20s)) {
    run.error = "kvp-agent did not start";
    return run;
  }
  auto participant = dds::Participant::create({.domain_id = domain, .config = config});
  if (!participant) {
    run.error = participant.error().message;
    return run;
  }
  auto& p = *participant;
  auto commands = dds::Writer<msg::StepCommand>::create(p).value();
  auto results = dds::Reader<msg::StepResult>::create(p).value();
  auto ws = dds::WaitSet::create(p).value();
  (void)ws.attach_reader(results.handle(), 1);
  const auto end = Clock::now() + 20s;
  while (
      (commands.matched_readers().value_or(0) < 1 || results.matched_writers().value_or(0) < 1) &&
      Clock::now() < end) {
    std::this_thread::sleep_for(10ms);
  }
  if (Clock::now() >= end) {
    run.error = "kvp-agent not matched";
    return run;
  }
  std::this_thread::sleep_for(300ms);  // let discovery settle on both sides
  msg::StepCommand c;
  c.robot_id = "bench1";
  c.role = msg::Role::kBase;
  c.request_id = "bench";
  c.action = "noop";
  for (int i = 0; i < warmup + round_trips; ++i) {
    c.command_id = static_cast<uint64_t>(i + 1);
    c.step_id = static_cast<uint32_t>(i);
    const auto t0 = Clock::now();
    if (!commands.write(c)) {
      run.error = "write failed";
      return run;
    }
    std::optional<Clock::time_point> accepted, succeeded;
    while (!succeeded) {
      auto woke = ws.wait(5s);
      if (!woke || woke->empty()) {
        run.error = fmt::format("no result for command {} within 5 s", c.command_id);
        return run;
      }
      (void)results.matched_writers();
      (void)results.liveliness();
      auto samples = results.take();
      if (!samples) continue;
      const auto now = Clock::now();
      for (const auto& s : *samples) {
        if (!s.info.valid_data || s.data.command_id != c.command_id) continue;
        if (s.data.state == msg::StepState::kAccepted) accepted = now;
        if (s.data.state == msg::StepState::kSucceeded) succeeded = now;
        if (s.data.state == msg::StepState::kRejected || s.data.state == msg::StepState::kFailed) {
          run.error = fmt::format("command {}: {}", c.command_id, s.data.reason);
          return run;
        }
      }
    }
    if (i < warmup) continue;
    const auto us = [&](Clock::time_point t) {
      return std::chrono::duration<double, std::micro>(t - t0).count();
    };
    if (accepted) run.to_accepted.push_back(us(*accepted));
    run.to_succeeded.push_back(us(*succeeded));
  }
  agent->kill(SIGTERM);
  (void)agent->wait(10s);
  return run;
}

struct DdsperfRun {
  double p50 = 0, p99 = 0;  // round trip, microseconds (ddsperf reports half of it)
  uint64_t count = 0;
  std::string error;
};

// ddsperf ping prints per-second lines "... 50% 11.4us 90% ... 99% 29.2us ... cnt 22607";
// its figures are half the measured round trip. The run's p50 (p99) is the count-weighted mean
// of the per-second p50s (p99s), the first second (discovery, warm-up) left out.
DdsperfRun run_ddsperf(uint32_t domain, int seconds) {
  DdsperfRun run;
  const std::string uri = std::string("CYCLONEDDS_URI=file://") + KVP_LOOPBACK_XML;
  const auto secs = std::to_string(seconds);
  auto pong =
      test::ChildProcess::spawn({"/usr/bin/env", uri, "ddsperf", "-i", std::to_string(domain), "-D",
                                 std::to_string(seconds + 5), "pong", "waitset"});
  auto ping = test::ChildProcess::spawn({"/usr/bin/env", uri, "ddsperf", "-i",
                                         std::to_string(domain), "-D", secs, "ping", "waitset"});
  if (!pong || !ping) {
    run.error = "cannot start ddsperf (package cyclonedds-tools)";
    return run;
  }
  // Drain ping's output until it exits (wait_for_line returns at EOF).
  (void)ping->wait_for_line("\x01never", std::chrono::seconds(seconds + 20));
  (void)ping->wait(5s);
  pong->kill(SIGTERM);
  const std::regex line(R"(\] (\d+\.\d+) .* 50% ([\d.]+)us .* 99% ([\d.]+)us .* cnt (\d+))");
  double w50 = 0, w99 = 0;
  // Leave the first second out, unless (a short run on a loaded machine) nothing else is left.
  for (const double skip_until : {1.5, 0.0}) {
    std::istringstream out(ping->output());
    std::string l;
    while (std::getline(out, l)) {
      std::smatch m;
      if (!std::regex_search(l, m, line) || std::stod(m[1]) < skip_until) continue;
      const double n = std::stod(m[4]);
      w50 += n * std::stod(m[2]);
      w99 += n * std::stod(m[3]);
      run.count += static_cast<uint64_t>(n);
    }
    if (run.count > 0) break;
  }
  if (run.count == 0) {
    run.error = "ddsperf reported no round trips";
    return run;
  }
  run.p50 = 2 * w50 / static_cast<double>(run.count);
  run.p99 = 2 * w99 / static_cast<double>(run.count);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"KVP step dispatch round trip vs ddsperf raw round trip"};
  int round_trips = 2000, warmup = 100, ddsperf_seconds = 10;
  uint32_t domain = 57, ddsperf_domain = 58, secure_domain = 59;
  std::string security_dir;
  app.add_option("--round-trips", round_trips)->capture_default_str();
  app.add_option("--warmup", warmup)->capture_default_str();
  app.add_option("--ddsperf-seconds", ddsperf_seconds)->capture_default_str();
  app.add_option("--domain-id", domain, "DDS domain of the agent")->capture_default_str();
  app.add_option("--ddsperf-domain-id", ddsperf_domain)->capture_default_str();
  app.add_option("--security-dir", security_dir,
                 "deployment of deploy/security/make-deployment.sh: measure secured too");
  app.add_option("--secure-domain-id", secure_domain)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const auto kvp_run = run_kvp(domain, round_trips, warmup, "");
  if (!kvp_run.error.empty()) {
    fmt::print(stderr, "KVP round trips failed: {}\n", kvp_run.error);
    return 1;
  }
  KvpRun secured;
  if (!security_dir.empty()) {
    secured = run_kvp(secure_domain, round_trips, warmup, security_dir);
    if (!secured.error.empty()) {
      fmt::print(stderr, "secured KVP round trips failed: {}\n", secured.error);
      return 1;
    }
  }
  const auto raw = run_ddsperf(ddsperf_domain, ddsperf_seconds);
  if (!raw.error.empty()) {
    fmt::print(stderr, "ddsperf failed: {}\n", raw.error);
    return 1;
  }
  const auto acc = stats(kvp_run.to_accepted);
  const auto done = stats(kvp_run.to_succeeded);
  fmt::print("| measure | samples | p50 (us) | p99 (us) | max (us) |\n");
  fmt::print("|---|---|---|---|---|\n");
  fmt::print(
      "| KVP step round trip: StepCommand -> STEP_SUCCEEDED (zero-work action) | {} | "
      "{:.1f} | {:.1f} | {:.1f} |\n",
      done.n, done.p50, done.p99, done.max);
  fmt::print("| KVP StepCommand -> STEP_ACCEPTED | {} | {:.1f} | {:.1f} | {:.1f} |\n", acc.n,
             acc.p50, acc.p99, acc.max);
  const auto sec = stats(secured.to_succeeded);
  if (!security_dir.empty()) {
    fmt::print(
        "| KVP step round trip, DDS Security (auth + access control + encryption) | {} | {:.1f} "
        "| {:.1f} | {:.1f} |\n",
        sec.n, sec.p50, sec.p99, sec.max);
  }
  fmt::print(
      "| ddsperf raw round trip (ping/pong waitset, 2 x reported) | {} | {:.1f} | {:.1f} "
      "| - |\n",
      raw.count, raw.p50, raw.p99);
  fmt::print("\nKVP / raw at p50: {:.1f}x   at p99: {:.1f}x\n", done.p50 / raw.p50,
             done.p99 / raw.p99);
  if (!security_dir.empty()) {
    fmt::print(
        "secured / plain at p50: {:.1f}x   at p99: {:.1f}x   secured / raw at p50: {:.1f}x\n",
        sec.p50 / done.p50, sec.p99 / done.p99, sec.p50 / raw.p50);
  }
  return 0;
}
