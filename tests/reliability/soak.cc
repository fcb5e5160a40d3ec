#include "soak.h"

#include <signal.h>

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

namespace kvp::test {

Scenario force_sensing_scenario() {
  return {"force_sensing", "lwr1", {"arm", "force"}, "force-03.kvp"};
}

Scenario mobile_manipulation_scenario() {
  return {"mobile_manipulation", "robotino1", {"base", "arm"}, "stacking-03.kvp"};
}

FleetOptions robust_fleet(const Scenario& s, uint32_t domain, int loss_permille, double speed) {
  FleetOptions o;
  o.domain = domain;
  o.scenario = s.name;
  o.robot = s.robot;
  o.roles = s.roles;
  o.speed = speed;
  o.loss_permille = loss_permille;
  // At 20-40 % loss discovery takes seconds and heartbeats arrive late: wait longer for the
  // robot, and declare an agent lost only after 6 s without a heartbeat (its lease: 4 s).
  o.server_yaml_extra = "supervision: {robot_wait: 40, agent_stale_after: 6}";
  o.agent_args = {"--liveliness-lease", "4"};
  return o;
}

int SoakResult::succeeded() const {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const RunResult& r) {
    return r.ended && r.state == msg::RequestState::kSucceeded;
  }));
}

int SoakResult::hung() const {
  return static_cast<int>(
      std::count_if(runs.begin(), runs.end(), [](const RunResult& r) { return !r.ended; }));
}

int SoakResult::replans() const {
  int n = 0;
  for (const auto& r : runs) n += r.revision > 1 ? static_cast<int>(r.revision) - 1 : 0;
  return n;
}

double SoakResult::mean_seconds() const {
  if (runs.empty()) return 0;
  double sum = 0;
  for (const auto& r : runs) sum += r.seconds;
  return sum / static_cast<double>(runs.size());
}

double SoakResult::max_seconds() const {
  double m = 0;
  for (const auto& r : runs) m = std::max(m, r.seconds);
  return m;
}

SoakResult soak(const Scenario& s, const FleetOptions& options, int runs,
                std::chrono::seconds limit) {
  SoakResult out;
  Fleet fleet(options);
  if (!fleet.start_all(std::chrono::seconds(90))) return out;
  out.started = true;
  for (int i = 0; i < runs; ++i) {
    if (i > 0) {
      // A fresh world. Under 40 % loss on a busy box the new simulator's first truth can take
      // long to reach the test's reader: try a second simulator before giving up the soak.
      bool up = false;
      for (int attempt = 0; attempt < 2 && !up; ++attempt) {
        fleet.kill_sim(SIGTERM);
        up = fleet.start_sim();
      }
      if (!up) {
        out.sim_restart_failed = true;
        break;
      }
    }
    const auto started = std::chrono::steady_clock::now();
    auto outcome = fleet.run(fleet.request(fmt::format("soak-{}", i), s.name, s.problem), limit);
    RunResult r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (outcome) {
      r.ended = true;
      r.state = outcome->state;
      r.reason = outcome->reason;
      r.revision = outcome->status.revision;
    } else {
      r.reason = outcome.error().message;
    }
    out.runs.push_back(std::move(r));
  }
  out.repeated = fleet.repeated_executions();
  return out;
}

}  // namespace kvp::test
