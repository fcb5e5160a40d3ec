#pragma once
// The simulated hardware of one (robot, role): executes the scenario's actions of that role in
// simulated real time (duration / speed), with sensing outcomes and faults from the truth and
// effects reported back to the simulator.
//
//   DdsTruthLink link = ...;
//   SimBackend arm({.robot_id = "lwr1", .role = msg::Role::kArm, .speed = 10}, scenario, link);
//   auto agent = Agent::create({...}, participant, arm);

#include <chrono>
#include <map>
#include <string>

#include "drivers/backend.h"
#include "drivers/sim/scenario.h"
#include "drivers/sim/truth_link.h"

namespace kvp::drivers::sim {

struct SimConfig {
  std::string robot_id;
  msg::Role role = msg::Role::kNone;
  /// Simulated seconds per wall-clock second: a 4 s motion takes 0.4 s at speed 10.
  double speed = 1.0;
  /// How long a step waits for the simulator's truth (a first one, or one that includes the
  /// steps it depends on) before it fails. Long because a restarted simulator must first be
  /// discovered: under heavy packet loss on a loaded machine that takes well over 5 s, and a
  /// step that waits loses nothing (the server supervises the agent, not the step's duration).
  std::chrono::milliseconds truth_timeout{30000};
  /// How long a step waits for the simulator to reflect its effects (a warning, not a failure).
  std::chrono::milliseconds report_timeout{2000};
};

/// Executes, for its role, the actions of the scenario. A step's simulated duration is the end
/// time of the commanded trajectory if there is one, else the action's `duration`. Faults: the
/// truth's fault list names the n-th execution of an action (counted by this backend), which
/// then fails at fraction `at` of its motion with the fault's reason. A stopped base motion
/// leaves the base where it stopped; other stopped steps change nothing.
///
/// Thread safety: as Backend; `link` must outlive the backend.
class SimBackend : public Backend {
 public:
  SimBackend(SimConfig config, const Scenario& scenario, TruthLink& link);

  std::vector<std::string> actions() const override;
  StepOutcome execute(const StepRequest& step, const ProgressFn& progress,
                      std::stop_token stop) override;

 private:
  SimConfig config_;
  std::map<std::string, ActionSpec> actions_;  // of this role only
  TruthLink& link_;
  std::map<std::string, uint32_t> executions_;  // per action name
};

}  // namespace kvp::drivers::sim
