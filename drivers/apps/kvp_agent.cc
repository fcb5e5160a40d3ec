// kvp-agent: the robot-side agents (base, arm, force sensor) of one robot with the simulated
// backend: one role per process, or several roles of one robot in one process.
//
//   kvp-agent --robot robotino1 --role arm --scenario deploy/scenarios/mobile_manipulation.yaml
//   kvp-agent --robot lwr1 --role arm,force --scenario deploy/scenarios/force_sensing.yaml
//
// Several roles share the process's one DDS participant (one participant index, one discovery
// endpoint) and each runs its own Agent loop on its own thread; see drivers/README.md for the
// trade-off. Prints "kvp-agent ready <robot>/<role> ..." on stdout once every role serves
// commands; SIGINT/SIGTERM shut all of them down cleanly (each AgentStatus instance is
// disposed). Exit status 0 on a clean shutdown.

#include <algorithm>
#include <cstdio>
#include <memory>
#include <thread>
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
  std::string robot, execution_log;
  std::vector<std::string> role_texts;
  double lease = msg::kAgentLease, heartbeat = msg::kHeartbeatPeriod;
  double truth_timeout = 30.0;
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
  app.add_option("--truth-timeout", truth_timeout,
                 "seconds a step waits for the simulator's truth before it fails")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--execution-log", execution_log,
                 "append one JSON line per step started (the exactly-once evidence)");
  app.add_option("--robot", robot, "robot id (as in the scenario)")->required();
  app.add_option("--role", role_texts,
                 "base, arm or force; several (--role arm,force or repeated) run in this one "
                 "process on one DDS participant")
      ->required()
      ->delimiter(',')
      ->check(CLI::IsMember({"base", "arm", "force", "force_sensor"}));
  CLI11_PARSE(app, argc, argv);
  drivers::apps::setup_logging("kvp-agent", options.log_level);
  std::vector<msg::Role> roles;
  for (const auto& text : role_texts) {
    const auto role = drivers::parse_role(text).value();
    if (std::find(roles.begin(), roles.end(), role) != roles.end()) {
      spdlog::error("--role {}: given twice", text);
      return 2;
    }
    roles.push_back(role);
  }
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
  for (auto role : roles) {
    if (scenario->actions_of(role).empty()) {
      spdlog::warn("scenario {} maps no action to role {}", options.scenario,
                   drivers::role_name(role));
    }
  }
  auto participant = dds::Participant::create(drivers::apps::domain_config(options));
  if (!participant) {
    spdlog::error("DDS participant: {}", participant.error().message);
    return 1;
  }
  // One truth link, backend and agent per role, all on the one participant. Each role keeps
  // its own objects, so a role behaves exactly as it does alone in a process.
  struct Hosted {
    std::unique_ptr<drivers::sim::DdsTruthLink> link;
    std::unique_ptr<drivers::sim::SimBackend> backend;
    std::unique_ptr<drivers::Agent> agent;
  };
  std::vector<Hosted> hosted;
  for (auto role : roles) {
    auto link = drivers::sim::DdsTruthLink::create(*participant, robot, role);
    if (!link) {
      spdlog::error("{}", link.error().message);
      return 1;
    }
    Hosted h;
    h.link = std::move(*link);
    h.backend = std::make_unique<drivers::sim::SimBackend>(
        drivers::sim::SimConfig{
            .robot_id = robot,
            .role = role,
            .speed = options.speed,
            .truth_timeout = std::chrono::milliseconds(static_cast<int64_t>(truth_timeout * 1000))},
        *scenario, *h.link);
    auto agent = drivers::Agent::create(
        {.robot_id = robot,
         .role = role,
         .heartbeat_period = std::chrono::nanoseconds(static_cast<int64_t>(heartbeat * 1e9)),
         .liveliness_lease = lease,
         .execution_log = execution_log},
        *participant, *h.backend);
    if (!agent) {
      spdlog::error("{}", agent.error().message);
      return 1;
    }
    h.agent = std::move(*agent);
    hosted.push_back(std::move(h));
  }
  const auto shutdown_all = [&] {
    for (auto& h : hosted) h.agent->request_shutdown();
  };
  signals.on_signal(shutdown_all);
  std::string ready;
  for (auto role : roles) ready += fmt::format(" {}/{}", robot, drivers::role_name(role));
  fmt::print("kvp-agent ready{}\n", ready);
  std::fflush(stdout);
  // The first role runs on this thread, the others on threads of their own. A role whose DDS
  // fails ends the process: a robot missing a role is lost to the server as a whole anyway.
  std::vector<int> failed(hosted.size(), 0);
  {
    std::vector<std::jthread> threads;
    for (size_t i = 1; i < hosted.size(); ++i) {
      threads.emplace_back([&, i] {
        auto ran = hosted[i].agent->run();
        if (!ran) {
          spdlog::error("{}", ran.error().message);
          failed[i] = 1;
          shutdown_all();
        }
      });
    }
    auto ran = hosted[0].agent->run();
    if (!ran) {
      spdlog::error("{}", ran.error().message);
      failed[0] = 1;
      shutdown_all();
    }
  }                       // joins the other roles' threads
  signals.on_signal({});  // no call into them once they are gone
  return std::count(failed.begin(), failed.end(), 1) > 0 ? 1 : 0;
}
