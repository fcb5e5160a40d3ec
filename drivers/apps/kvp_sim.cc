// kvp-sim: the simulator. Holds the ground truth of a scenario, publishes it as WorldState
// "simulator" (observable) and "simulator/truth" (with hidden attributes and faults), and
// merges the effects the simulated agents report.
//
//   kvp-sim --scenario deploy/scenarios/force_sensing.yaml --domain-id 0
//
// Prints "kvp-sim ready" on stdout once it publishes; SIGINT/SIGTERM stop it (it disposes both
// world states).

#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "apps/common.h"
#include "drivers/shutdown_signal.h"
#include "drivers/sim/simulator.h"
#include "kvp/version.h"

using namespace kvp;

int main(int argc, char** argv) {
  drivers::ShutdownSignal signals;  // before any thread starts
  CLI::App app{"KVP simulator"};
  drivers::apps::CommonOptions options;
  add_common_options(app, options);
  app.set_version_flag("--version", "kvp-sim " KVP_VERSION);
  app.get_option("--scenario")->required();
  CLI11_PARSE(app, argc, argv);
  drivers::apps::setup_logging("kvp-sim", options.log_level);
  auto scenario = drivers::sim::load_scenario(options.scenario);
  if (!scenario) {
    spdlog::error("{}", scenario.error().message);
    return 2;
  }
  auto participant = dds::Participant::create(drivers::apps::domain_config(options));
  if (!participant) {
    spdlog::error("DDS participant: {}", participant.error().message);
    return 1;
  }
  auto sim = drivers::sim::Simulator::create(*participant, *scenario);
  if (!sim) {
    spdlog::error("{}", sim.error().message);
    return 1;
  }
  signals.on_signal([&] { (*sim)->request_shutdown(); });
  spdlog::info("simulating '{}': {} objects, {} robots, {} locations, {} faults", scenario->name,
               scenario->objects.size(), scenario->robots.size(), scenario->locations.size(),
               scenario->faults.size());
  fmt::print("kvp-sim ready\n");
  std::fflush(stdout);
  auto ran = (*sim)->run();
  signals.on_signal({});  // no call into it once it is gone
  if (!ran) {
    spdlog::error("{}", ran.error().message);
    return 1;
  }
  return 0;
}
