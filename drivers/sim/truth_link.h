#pragma once
// How a simulated agent sees and changes the simulator's ground truth. The DDS implementation
// (drivers/sim/dds_truth_link.h) reads WorldState "simulator/truth" and writes the agent's own
// source "agent/<robot>/<role>", which the simulator merges; unit tests use an in-memory one.

#include <chrono>
#include <optional>
#include <vector>

#include "idl/msg/types.h"

namespace kvp::drivers::sim {

/// Thread safety: called from the agent's worker thread, one step at a time.
class TruthLink {
 public:
  virtual ~TruthLink() = default;
  /// The latest truth, waiting up to `timeout` for a first one; nullopt if none came.
  virtual std::optional<msg::WorldState> truth(std::chrono::milliseconds timeout) = 0;
  struct Reported {
    std::optional<msg::WorldDependency> sent;  ///< the report's source and sequence, if written
    bool reflected = false;                    ///< the truth showed it within the time-out
  };
  /// Reports a step's changes (drivers/sim/effects.h) and waits up to `timeout` until the truth
  /// reflects them. A report written but not yet reflected still names its dependency, so that
  /// later steps wait for it rather than act on a stale view.
  virtual Reported report(const msg::WorldState& changes, std::chrono::milliseconds timeout) = 0;
  /// Waits until the truth includes every report in `deps` (WorldState::includes); returns the
  /// ones still missing after `timeout` (empty: all seen).
  virtual std::vector<msg::WorldDependency> wait_for(const std::vector<msg::WorldDependency>& deps,
                                                     std::chrono::milliseconds timeout) = 0;
};

}  // namespace kvp::drivers::sim
