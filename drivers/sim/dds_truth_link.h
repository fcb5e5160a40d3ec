#pragma once
// TruthLink over DDS: reads WorldState "simulator/truth", reports effects as WorldState
// "agent/<robot>/<role>" (drivers/README.md, "Effects back to the simulator").

#include <memory>

#include "drivers/error.h"
#include "drivers/sim/truth_link.h"
#include "idl/dds/typed.h"

namespace kvp::drivers::sim {

/// Thread safety: as TruthLink. `participant` must outlive it.
class DdsTruthLink : public TruthLink {
 public:
  static Result<std::unique_ptr<DdsTruthLink>> create(const dds::Participant& participant,
                                                      const std::string& robot_id, msg::Role role);

  std::optional<msg::WorldState> truth(std::chrono::milliseconds timeout) override;
  Reported report(const msg::WorldState& changes, std::chrono::milliseconds timeout) override;
  std::vector<msg::WorldDependency> wait_for(const std::vector<msg::WorldDependency>& deps,
                                             std::chrono::milliseconds timeout) override;

 private:
  DdsTruthLink(dds::Reader<msg::WorldState> reader, dds::Writer<msg::WorldState> writer,
               std::string source)
      : reader_(std::move(reader)),
        writer_(std::move(writer)),
        source_(std::move(source)),
        sequence_(wall_clock_sequence()) {}
  static uint64_t wall_clock_sequence();
  /// The dependencies of `deps` that the latest truth does not include.
  std::vector<msg::WorldDependency> missing(const std::vector<msg::WorldDependency>& deps) const;
  void refresh();

  dds::Reader<msg::WorldState> reader_;
  dds::Writer<msg::WorldState> writer_;
  std::string source_;
  std::optional<msg::WorldState> latest_;
  dds_instance_handle_t latest_writer_ = 0;  // the simulator's writer that published latest_
  dds_time_t latest_time_ = 0;               // its source timestamp
  // Report sequence numbers start at the wall clock's nanoseconds, so the reports of a restarted
  // agent are not mistaken by a running simulator for old ones (it keeps the last per source).
  uint64_t sequence_;
};

}  // namespace kvp::drivers::sim
