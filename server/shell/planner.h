#pragma once
// What the DDS shell's worker pool calls to plan a job. The real implementation adapts the
// planning core (server/core); it must be thread-safe: several workers call it at once.

#include <map>
#include <memory>
#include <string>

#include "idl/msg/types.h"
#include "server/engine/outbox.h"

namespace kvp::server {

/// The latest world state of each source the server plans from.
using WorldView = std::map<std::string, msg::WorldState>;

class Planner {
 public:
  virtual ~Planner() = default;
  /// Plans a job; never throws; polls `job.cancel`. The result's plan status says what came of
  /// it (PLAN_INVALID with a reason for a bad request).
  virtual PlanJobResult plan(const PlanJob& job, const WorldView& world) = 0;
};

}  // namespace kvp::server
