#include "drivers/sim/simulator.h"

#include <spdlog/spdlog.h>

#include "idl/msg/time.h"

namespace kvp::drivers::sim {

Result<std::unique_ptr<Simulator>> Simulator::create(const dds::Participant& participant,
                                                     const Scenario& scenario) {
  // The topic's profile (keep last 1 per source) is enough: an agent writes its next report
  // only after the truth reflects the previous one (DdsTruthLink::report). (A reader with a
  // deeper history would need a topic QoS of its own, which Cyclone refuses on one participant.)
  auto reader = dds::Reader<msg::WorldState>::create(participant);
  if (!reader) return std::unexpected(Error{reader.error().message});
  auto writer = dds::Writer<msg::WorldState>::create(participant);
  if (!writer) return std::unexpected(Error{writer.error().message});
  auto waitset = dds::WaitSet::create(participant);
  if (!waitset) return std::unexpected(Error{waitset.error().message});
  if (auto ok = waitset->attach_reader(reader->handle(), 1); !ok) {
    return std::unexpected(Error{ok.error().message});
  }
  return std::unique_ptr<Simulator>(
      new Simulator(World(scenario), std::move(*reader), std::move(*writer), std::move(*waitset)));
}

void Simulator::request_shutdown() {
  shutdown_ = true;
  waitset_.wake();
}

void Simulator::publish() {
  for (const auto& w : {world_.observable(), world_.truth()}) {
    if (auto ok = writer_.write(w); !ok) {
      spdlog::warn("simulator: publishing {}: {}", w.source_id, ok.error().message);
    }
  }
}

Result<void> Simulator::run() {
  started_ = msg::to_seconds(msg::now());
  publish();
  while (!shutdown_) {
    auto woke = waitset_.wait(std::chrono::seconds(1));
    if (!woke) return std::unexpected(Error{woke.error().message});
    waitset_.reset_wake();
    auto samples = reader_.take();
    if (!samples) return std::unexpected(Error{samples.error().message});
    bool changed = false;
    for (const auto& s : *samples) {
      if (!s.info.valid_data || !s.data.source_id.starts_with("agent/")) continue;
      if (msg::to_seconds(s.data.stamp) < started_) {
        spdlog::info("simulator: ignored {} #{}: reported before this simulator started",
                     s.data.source_id, s.data.sequence_number);
        continue;
      }
      if (world_.merge(s.data)) {
        spdlog::info("simulator: merged {} #{} ({} objects, {} robots)", s.data.source_id,
                     s.data.sequence_number, s.data.objects.size(), s.data.robots.size());
        changed = true;
      }
    }
    if (changed) publish();
  }
  spdlog::info("simulator: shutting down");
  for (const auto& w : {world_.observable(), world_.truth()}) (void)writer_.dispose(w);
  return {};
}

}  // namespace kvp::drivers::sim
