#include "drivers/sim/dds_truth_link.h"

#include <thread>

#include <spdlog/spdlog.h>

#include "drivers/sim/effects.h"
#include "drivers/sim/world.h"
#include "idl/msg/time.h"

namespace kvp::drivers::sim {

Result<std::unique_ptr<DdsTruthLink>> DdsTruthLink::create(const dds::Participant& participant,
                                                           const std::string& robot_id,
                                                           msg::Role role) {
  auto reader = dds::Reader<msg::WorldState>::create(participant);
  if (!reader) return std::unexpected(Error{reader.error().message});
  auto writer = dds::Writer<msg::WorldState>::create(participant);
  if (!writer) return std::unexpected(Error{writer.error().message});
  return std::unique_ptr<DdsTruthLink>(
      new DdsTruthLink(std::move(*reader), std::move(*writer), agent_source(robot_id, role)));
}

void DdsTruthLink::refresh() {
  auto samples = reader_.take();
  if (!samples) {
    spdlog::warn("truth link: {}", samples.error().message);
    return;
  }
  for (auto& s : *samples) {
    if (!s.info.valid_data) {
      // The simulator disposed its truth (it shut down): forget it.
      if (s.data.source_id == kTruthSource) latest_.reset();
      continue;
    }
    if (s.data.source_id != kTruthSource) continue;
    if (latest_ && s.data.sequence_number < latest_->sequence_number) continue;
    latest_ = std::move(s.data);
  }
}

std::optional<msg::WorldState> DdsTruthLink::truth(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  refresh();
  while (!latest_ && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    refresh();
  }
  return latest_;
}

bool DdsTruthLink::report(const msg::WorldState& changes, std::chrono::milliseconds timeout) {
  msg::WorldState r = changes;
  r.source_id = source_;
  r.sequence_number = ++sequence_;
  r.stamp = msg::now();
  if (auto ok = writer_.write(r); !ok) {
    spdlog::warn("truth link: report: {}", ok.error().message);
    return false;
  }
  // Wait until the simulator's truth shows the change, so that the next step (of any agent),
  // commanded after this one's result, sees the world as this step left it.
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    refresh();
    if (latest_ && reflects(*latest_, changes)) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace kvp::drivers::sim
