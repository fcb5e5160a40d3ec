#pragma once
// The worker pool's Planner backed by the planning core: converts a wire request (and the
// executed history) to a core request and the core's plan back to a wire plan.

#include <expected>
#include <memory>
#include <string>

#include "server/core/planning_core.h"
#include "server/shell/planner.h"

namespace kvp::server {

/// Thread-safe (the core's plan() is).
class CorePlanner final : public Planner {
 public:
  explicit CorePlanner(std::shared_ptr<const core::PlanningCore> core) : core_(std::move(core)) {}
  PlanJobResult plan(const PlanJob& job, const WorldView& world) override;
  std::optional<std::string> world_contradiction(const msg::PlanRequest& request,
                                                 const std::vector<ExecutedStep>& history,
                                                 const std::vector<std::string>& exclude,
                                                 const WorldView& world) override;

 private:
  std::shared_ptr<const core::PlanningCore> core_;
};

/// Conversions, exposed for tests. A step's motion comes from the motion payload among its
/// extern* payloads (server/core/motion_payload.h); a payload that does not decode makes the
/// plan INVALID with the reason. No motion payload: an empty motion.
msg::Plan to_wire(const core::Plan& plan);
std::expected<msg::Motion, std::string> motion_from_payloads(
    const std::vector<std::string>& payloads);

/// Where the world shows each object: the named locations (of any source) within `within` m of
/// its position. Objects held (attribute held_by) or named in `exclude` are left out.
std::vector<core::SeenObject> seen_objects(const WorldView& world, double within,
                                           const std::vector<std::string>& exclude);
core::Outcome to_core(const msg::Outcome& o);

}  // namespace kvp::server
