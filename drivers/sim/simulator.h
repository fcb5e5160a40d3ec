#pragma once
// The simulator process's core: holds a World (drivers/sim/world.h), publishes it as WorldState
// "simulator" (observable) and "simulator/truth" (everything), and merges the effects agents
// report under "agent/<robot>/<role>". All DDS work on the thread calling run().
//
//   auto sim = Simulator::create(participant, scenario).value();
//   signals.on_signal([&] { sim->request_shutdown(); });
//   sim->run();  // disposes both instances on the way out

#include <atomic>
#include <cstddef>
#include <memory>

#include "drivers/error.h"
#include "drivers/sim/world.h"
#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"

namespace kvp::drivers::sim {

/// Thread safety: run() from one thread, request_shutdown() from any.
class Simulator {
 public:
  static Result<std::unique_ptr<Simulator>> create(const dds::Participant& participant,
                                                   const Scenario& scenario);
  Result<void> run();
  void request_shutdown();

 private:
  Simulator(World world, dds::Reader<msg::WorldState> reader, dds::Writer<msg::WorldState> writer,
            dds::WaitSet waitset)
      : world_(std::move(world)),
        reader_(std::move(reader)),
        writer_(std::move(writer)),
        waitset_(std::move(waitset)) {}
  void publish();

  World world_;
  dds::Reader<msg::WorldState> reader_;
  dds::Writer<msg::WorldState> writer_;
  dds::WaitSet waitset_;
  std::atomic<bool> shutdown_{false};
  // Wall-clock seconds when this simulator started: an agent's report stamped before it is a
  // leftover of an earlier simulator run (transient-local history), not a change of this world.
  double started_ = 0;
};

}  // namespace kvp::drivers::sim
