#pragma once
// The hardware interface of an agent: what a real driver (or the simulator) implements.
//
//   class MyArm : public kvp::drivers::Backend {
//    public:
//     std::vector<std::string> actions() const override { return {"pickUp", "putDown"}; }
//     StepOutcome execute(const StepRequest& step, const ProgressFn& progress,
//                         std::stop_token stop) override {
//       while (!done()) {
//         if (stop.stop_requested()) { halt(); return StepOutcome::canceled("stopped"); }
//         progress(fraction_done());  // 0..1
//         ...
//       }
//       return StepOutcome::succeeded();
//     }
//   };
//
// The agent runtime (drivers/agent.h) owns the protocol: acknowledgement, rejection of unknown
// actions and of commands while busy, duplicate suppression, progress and heartbeats. A backend
// only executes one step at a time and says how it ended.

#include <functional>
#include <stop_token>
#include <string>
#include <vector>

#include "idl/msg/types.h"

namespace kvp::drivers {

/// One step to execute, as the server commanded it (fields of msg::StepCommand).
struct StepRequest {
  uint64_t command_id = 0;  // with the issuing server's incarnation, names the command
  uint64_t incarnation = 0;
  std::string request_id;
  uint32_t step_id = 0;
  std::string action;                  // an action name from Backend::actions()
  std::vector<std::string> arguments;  // the action's arguments, in the domain's order
  msg::Motion motion;                  // planned trajectory (may be empty); world frame, SI units
  /// World effects of earlier steps (of any agent) this step relies on: a backend that reads
  /// the world waits, bounded, until its view includes them, instead of acting on a stale view.
  std::vector<msg::WorldDependency> depends_on;
};

/// How a step ended.
struct StepOutcome {
  enum class Status { kSucceeded, kFailed, kCanceled };
  Status status = Status::kSucceeded;
  msg::Outcome outcome;  // the sensing outcome of a sensing action, kind kNone otherwise
  std::string reason;    // why it failed or was canceled; empty on success
  /// Where the step's effect on the world shows (e.g. the simulator report it made), so that
  /// later steps can depend on it; empty source_id when it changed nothing observable.
  msg::WorldDependency effect;

  static StepOutcome succeeded(msg::Outcome sensed = {}, msg::WorldDependency effect = {}) {
    return {Status::kSucceeded, std::move(sensed), {}, std::move(effect)};
  }
  static StepOutcome failed(std::string why) { return {Status::kFailed, {}, std::move(why), {}}; }
  static StepOutcome canceled(std::string why) {
    return {Status::kCanceled, {}, std::move(why), {}};
  }
};

/// Reports the fraction of the step done, 0..1 (values outside are clamped). Cheap, callable
/// as often as the backend likes; the runtime publishes the latest value every heartbeat.
using ProgressFn = std::function<void(float)>;

/// A robot-side executor of steps for one (robot, role).
///
/// Threading: execute() is called on a worker thread owned by the runtime, never concurrently
/// with itself; actions() may be called from the runtime's thread at any time, also while a
/// step executes, so it must be thread safe (typically a constant list). A stop request arrives
/// through `stop` from another thread: execute() must notice it promptly (within about one
/// heartbeat period, kHeartbeatPeriod = 0.2 s), bring the hardware to a safe halt and return
/// StepOutcome::canceled. execute() must not throw; if it does, the step FAILS with the message.
class Backend {
 public:
  virtual ~Backend() = default;

  /// The action names this backend executes; the runtime rejects any other.
  virtual std::vector<std::string> actions() const = 0;

  /// Executes one step to its end, calling `progress` along the way.
  virtual StepOutcome execute(const StepRequest& step, const ProgressFn& progress,
                              std::stop_token stop) = 0;
};

}  // namespace kvp::drivers
