// kvp-agent: one robot-side agent (base, arm or force sensor) with the simulated backend.
//
//   kvp-agent --robot robotino1 --role arm --scenario deploy/scenarios/mobile_manipulation.yaml
//
// Prints "kvp-agent ready" on stdout once it serves commands; SIGINT/SIGTERM shut it down
// cleanly (its AgentStatus instance is disposed). Exit status 0 on a clean shutdown.

#include <algorithm>
#include <cstdio>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "apps/common.h"
#include "drivers/agent.h"
#include "drivers/role.h"
#include "drivers/shutdown_signal.h"
#include "drivers/sim/dds_truth_link.h"
#include "drivers/sim/sim_backend.h"
#include "kvp/version.h"

using namespace kvp;

int main(int argc, char** argv) {
  drivers::ShutdownSignal signals;  // before any thread starts
  CLI::App app{"KVP robot agent (simulated backend)"};
  drivers::apps::CommonOptions options;
  std::string robot, role_text, execution_log;
  double lease = msg::kAgentLease, heartbeat = msg::kHeartbeatPeriod;
  add_common_options(app, options);
  app.set_version_flag("--version", "kvp-agent " KVP_VERSION);
  app.add_option("--liveliness-lease", lease,
                 "seconds after this process stops before a server declares the agent lost; "
                 "raise on a loaded machine (server.yaml supervision.agent_stale_after follows)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--heartbeat-period", heartbeat, "seconds between AgentStatus heartbeats")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--execution-log", execution_log,
                 "append one JSON line per step started (the exactly-once evidence)");
  app.add_option("--robot", robot, "robot id (as in the scenario)")->required();
  app.add_option("--role", role_text, "base, arm or force")
      ->required()
      ->check(CLI::IsMember({"base", "arm", "force", "force_sensor"}));
  CLI11_PARSE(app, argc, argv);
  drivers::apps::setup_logging("kvp-agent", options.log_level);
  const auto role = drivers::parse_role(role_text).value();
  if (options.scenario.empty()) {
    spdlog::error("--scenario is required: the simulated backend takes its actions from it");
    return 2;
  }
  auto scenario = drivers::sim::load_scenario(options.scenario);
  if (!scenario) {
    spdlog::error("{}", scenario.error().message);
    return 2;
  }
  // A robot the scenario does not know would serve no command: refuse it rather than report
  // "ready" for a robot the simulator never moves.
  const bool known = std::any_of(scenario->robots.begin(), scenario->robots.end(),
                                 [&](const msg::RobotState& r) { return r.id == robot; });
  if (!known) {
    std::vector<std::string> ids;
    for (const auto& r : scenario->robots) ids.push_back(r.id);
    spdlog::error("--robot {}: not a robot of scenario {} (robots: {})", robot, options.scenario,
                  fmt::join(ids, ", "));
    return 2;
  }
  if (scenario->actions_of(role).empty()) {
    spdlog::warn("scenario {} maps no action to role {}", options.scenario, role_text);
  }
  auto participant = dds::Participant::create(drivers::apps::domain_config(options));
  if (!participant) {
    spdlog::error("DDS participant: {}", participant.error().message);
    return 1;
  }
  auto link = drivers::sim::DdsTruthLink::create(*participant, robot, role);
  if (!link) {
    spdlog::error("{}", link.error().message);
    return 1;
  }
  drivers::sim::SimBackend backend({.robot_id = robot, .role = role, .speed = options.speed},
                                   *scenario, **link);
  auto agent = drivers::Agent::create(
      {.robot_id = robot,
       .role = role,
       .heartbeat_period = std::chrono::nanoseconds(static_cast<int64_t>(heartbeat * 1e9)),
       .liveliness_lease = lease,
       .execution_log = execution_log},
      *participant, backend);
  if (!agent) {
    spdlog::error("{}", agent.error().message);
    return 1;
  }
  signals.on_signal([&] { (*agent)->request_shutdown(); });
  fmt::print("kvp-agent ready {}/{}\n", robot, drivers::role_name(role));
  std::fflush(stdout);
  auto ran = (*agent)->run();
  signals.on_signal({});  // no call into it once it is gone
  if (!ran) {
    spdlog::error("{}", ran.error().message);
    return 1;
  }
  return 0;
}
