#pragma once
// What the execution engine asks the world to do. The DDS shell implements it by writing
// samples and queueing planning jobs; tests implement it by recording.

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "idl/msg/types.h"

namespace kvp::server {

/// A step that has run, with the sensing outcome it reported: the history a replanning starts
/// from.
struct ExecutedStep {
  std::string action;
  std::vector<std::string> arguments;
  msg::Outcome outcome;
};

/// A planning job for the worker pool. `cancel` is shared with the engine, which sets it when
/// the request is canceled; the planner polls it.
struct PlanJob {
  std::string request_id;
  std::string client_id;
  uint32_t revision = 0;
  msg::PlanRequest request;
  std::string robot_id;               // "" when planning only
  std::vector<ExecutedStep> history;  // steps already executed, in order
  std::shared_ptr<std::atomic<bool>> cancel;
};

/// The planner's answer to a job: `plan.nodes` carry step ids, actions, arguments, roles and
/// motions; robot ids are filled in by the engine.
struct PlanJobResult {
  std::string request_id;
  std::string client_id;
  uint32_t revision = 0;
  msg::Plan plan;
};

/// Called by the engine on its own thread; implementations must not call back into the engine.
class Outbox {
 public:
  virtual ~Outbox() = default;
  virtual void send_command(const msg::StepCommand& command) = 0;
  virtual void publish_plan(const msg::Plan& plan) = 0;
  virtual void publish_status(const msg::ExecutionStatus& status) = 0;
  virtual void start_planning(PlanJob job) = 0;
  /// Whether the latest world state contradicts the knowledge `history` leads to (an object
  /// seen elsewhere than known), ignoring the objects in `exclude` (the last step just moved
  /// them: the world may not show that yet). A description of the contradiction, or nullopt.
  /// Synchronous and cheap (no search). Default: no world to compare with.
  virtual std::optional<std::string> world_contradiction(const msg::PlanRequest& request,
                                                         const std::vector<ExecutedStep>& history,
                                                         const std::vector<std::string>& exclude) {
    (void)request, (void)history, (void)exclude;
    return std::nullopt;
  }
  /// For fleet dispatch: per robot of `robots`, the planar distance (m) from its base to the
  /// nearest of the objects named in `task_names` (a plan's step arguments), where the latest
  /// world state gives both poses; robots without one are left out. Synchronous and cheap (no
  /// search). Default: no world, no distances.
  virtual std::map<std::string, double> robot_distances(
      const std::vector<std::string>& robots, const std::vector<std::string>& task_names) {
    (void)robots, (void)task_names;
    return {};
  }
};

}  // namespace kvp::server
