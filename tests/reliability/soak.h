#pragma once
// Repeated end-to-end runs of one scenario on one Fleet: the soak test and the loss benchmark.
// Each run starts from a fresh world (the simulator is restarted; agents and server keep
// running), sends one plan-and-execute request and waits for its outcome.

#include <chrono>
#include <string>
#include <vector>

#include "fleet.h"

namespace kvp::test {

struct Scenario {
  std::string name;   ///< deploy/scenarios/<name>.yaml and the server's domain
  std::string robot;  ///< executes it
  std::vector<std::string> roles;
  std::string problem;  ///< deploy/domains/problems/<problem>
};
Scenario force_sensing_scenario();
Scenario mobile_manipulation_scenario();

/// Server and agent settings for a lossy or loaded machine (server.yaml `supervision:` and
/// kvp-agent options): what the soak test runs with and server/README.md documents.
FleetOptions robust_fleet(const Scenario& s, uint32_t domain, int loss_permille, double speed);

struct RunResult {
  msg::RequestState state = msg::RequestState::kAborted;
  bool ended = false;  ///< reached a terminal state (else: an error, e.g. a time-out)
  std::string reason;  ///< the terminal reason or the error
  double seconds = 0;  ///< request sent to terminal state
  uint32_t revision = 0;
};

struct SoakResult {
  std::vector<RunResult> runs;
  std::vector<std::string>
      repeated;                     ///< steps executed more than once (Fleet::repeated_executions)
  bool started = false;             ///< the deployment came up
  bool sim_restart_failed = false;  ///< a run could not start: no fresh simulator came up
  int succeeded() const;
  int hung() const;  ///< runs that never ended
  int replans() const;
  double mean_seconds() const;
  double max_seconds() const;
};

/// `runs` runs of `s`, each with `limit` to end.
SoakResult soak(const Scenario& s, const FleetOptions& options, int runs,
                std::chrono::seconds limit);

}  // namespace kvp::test
