#pragma once
// How a simulated agent sees and changes the simulator's ground truth. The DDS implementation
// (drivers/sim/dds_truth_link.h) reads WorldState "simulator/truth" and writes the agent's own
// source "agent/<robot>/<role>", which the simulator merges; unit tests use an in-memory one.

#include <chrono>
#include <optional>

#include "idl/msg/types.h"

namespace kvp::drivers::sim {

/// Thread safety: called from the agent's worker thread, one step at a time.
class TruthLink {
 public:
  virtual ~TruthLink() = default;
  /// The latest truth, waiting up to `timeout` for a first one; nullopt if none came.
  virtual std::optional<msg::WorldState> truth(std::chrono::milliseconds timeout) = 0;
  /// Reports a step's changes (drivers/sim/effects.h); returns once the truth reflects them,
  /// false if it does not within `timeout`.
  virtual bool report(const msg::WorldState& changes, std::chrono::milliseconds timeout) = 0;
};

}  // namespace kvp::drivers::sim
