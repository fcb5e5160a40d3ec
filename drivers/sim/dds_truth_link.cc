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
    if (s.data.source_id != kTruthSource) continue;
    const bool same_writer = latest_ && s.info.publication_handle == latest_writer_;
    if (!s.info.valid_data) {
      // The simulator disposed its truth (it shut down): forget it, unless a restarted
      // simulator has published since (another writer of the same instance).
      if (same_writer) latest_.reset();
      continue;
    }
    // One simulator's sequence numbers increase; a restarted one counts from 1 again, so a
    // sample of another writer is taken when it is newer.
    if (latest_ && (same_writer ? s.data.sequence_number < latest_->sequence_number
                                : s.info.source_timestamp < latest_time_)) {
      continue;
    }
    latest_writer_ = s.info.publication_handle;
    latest_time_ = s.info.source_timestamp;
    latest_ = std::move(s.data);
  }
}

uint64_t DdsTruthLink::wall_clock_sequence() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

std::vector<msg::WorldDependency> DdsTruthLink::missing(
    const std::vector<msg::WorldDependency>& deps) const {
  std::vector<msg::WorldDependency> out;
  for (const auto& d : deps) {
    bool seen = false;
    if (latest_) {
      for (const auto& inc : latest_->includes) {
        if (inc.source_id == d.source_id && inc.sequence_number >= d.sequence_number) seen = true;
      }
    }
    if (!seen) out.push_back(d);
  }
  return out;
}

std::vector<msg::WorldDependency> DdsTruthLink::wait_for(
    const std::vector<msg::WorldDependency>& deps, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  refresh();
  auto left = missing(deps);
  while (!left.empty() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    refresh();
    left = missing(deps);
  }
  return left;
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

TruthLink::Reported DdsTruthLink::report(const msg::WorldState& changes,
                                         std::chrono::milliseconds timeout) {
  msg::WorldState r = changes;
  r.source_id = source_;
  r.sequence_number = ++sequence_;
  r.stamp = msg::now();
  if (auto ok = writer_.write(r); !ok) {
    spdlog::warn("truth link: report: {}", ok.error().message);
    return {};
  }
  const msg::WorldDependency sent{source_, r.sequence_number};
  // Wait until the simulator's truth shows the change, so that the next step (of any agent),
  // commanded after this one's result, sees the world as this step left it.
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    refresh();
    if (latest_ && reflects(*latest_, changes) && missing({sent}).empty()) return {sent, true};
    if (std::chrono::steady_clock::now() >= end) return {sent, false};
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace kvp::drivers::sim
