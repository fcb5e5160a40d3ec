#pragma once
// What the DDS shell's worker pool calls to plan a job. The real implementation adapts the
// planning core (server/core); it must be thread-safe: several workers call it at once.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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
  /// Outbox::world_contradiction against `world`. Default: the world is not compared.
  virtual std::optional<std::string> world_contradiction(const msg::PlanRequest& request,
                                                         const std::vector<ExecutedStep>& history,
                                                         const std::vector<std::string>& exclude,
                                                         const WorldView& world) {
    (void)request, (void)history, (void)exclude, (void)world;
    return std::nullopt;
  }
};

}  // namespace kvp::server
