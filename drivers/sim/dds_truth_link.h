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
  bool report(const msg::WorldState& changes, std::chrono::milliseconds timeout) override;

 private:
  DdsTruthLink(dds::Reader<msg::WorldState> reader, dds::Writer<msg::WorldState> writer,
               std::string source)
      : reader_(std::move(reader)), writer_(std::move(writer)), source_(std::move(source)) {}
  void refresh();

  dds::Reader<msg::WorldState> reader_;
  dds::Writer<msg::WorldState> writer_;
  std::string source_;
  std::optional<msg::WorldState> latest_;
  uint64_t sequence_ = 0;
};

}  // namespace kvp::drivers::sim
