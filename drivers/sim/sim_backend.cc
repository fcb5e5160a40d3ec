#include "drivers/sim/sim_backend.h"

#include <algorithm>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "drivers/sim/effects.h"

namespace kvp::drivers::sim {
namespace {

double motion_duration(const msg::Motion& m) {
  double d = -1;
  if (!m.joints.points.empty()) d = std::max(d, m.joints.points.back().time_from_start);
  if (!m.base.empty()) d = std::max(d, m.base.back().time_from_start);
  return d;
}

}  // namespace

SimBackend::SimBackend(SimConfig config, const Scenario& scenario, TruthLink& link)
    : config_(std::move(config)), link_(link) {
  for (const auto& [name, spec] : scenario.actions) {
    if (spec.role == config_.role) actions_.emplace(name, spec);
  }
  if (!(config_.speed > 0)) config_.speed = 1.0;
}

std::vector<std::string> SimBackend::actions() const {
  std::vector<std::string> out;
  for (const auto& [name, spec] : actions_) out.push_back(name);
  return out;
}

StepOutcome SimBackend::execute(const StepRequest& step, const ProgressFn& progress,
                                std::stop_token stop) {
  const auto it = actions_.find(step.action);
  if (it == actions_.end())
    return StepOutcome::failed(fmt::format("unknown action '{}'", step.action));
  const ActionSpec& spec = it->second;
  const uint32_t execution = ++executions_[spec.name];

  Effects effects;
  std::optional<FaultSpec> fault;
  const bool needs_truth = spec.effect != Effect::kNone || spec.senses();
  if (!step.depends_on.empty()) {
    // The effects of the steps this one follows (of any agent) must show in the truth first:
    // another agent's grasp may not have reached this agent's view yet.
    const auto missing = link_.wait_for(step.depends_on, config_.truth_timeout);
    if (!missing.empty()) {
      return StepOutcome::failed(
          fmt::format("the world view does not include {} #{} after {} ms (is kvp-sim running?)",
                      missing.front().source_id, missing.front().sequence_number,
                      config_.truth_timeout.count()));
    }
  }
  std::optional<msg::WorldState> truth =
      link_.truth(needs_truth ? config_.truth_timeout : std::chrono::milliseconds(0));
  if (needs_truth && !truth) {
    return StepOutcome::failed(
        "no ground truth from the simulator (is kvp-sim running on this DDS domain?)");
  }
  if (truth) {
    for (const auto& o : truth->objects) {
      auto f = fault_from_object(o);
      if (f && f->action == spec.name && (f->execution == 0 || f->execution == execution) &&
          (f->robot.empty() || f->robot == config_.robot_id)) {
        fault = std::move(f);
        break;
      }
    }
    if (fault && !fault->displace.empty()) {
      // Not this robot's failure: the world changes under it while its step runs normally.
      if (auto change = displacement(*truth, fault->displace, fault->to)) {
        spdlog::info("sim {}: {} moved to {} by someone else", config_.robot_id, fault->displace,
                     fault->to);
        (void)link_.report(*change, config_.report_timeout);
      }
      fault.reset();
    }
    if (needs_truth) {
      effects = compute_effects(spec, step.arguments, *truth, config_.robot_id, step.motion.base);
      if (effects.outcome.status != StepOutcome::Status::kSucceeded) return effects.outcome;
    }
    // The arm ends where its commanded trajectory ends, so the next plan starts from there.
    add_joint_goal(effects, *truth, config_.robot_id, step.motion.joints);
  }

  const double sim_seconds = std::max(
      0.0, motion_duration(step.motion) >= 0 ? motion_duration(step.motion) : spec.duration);
  const auto wall = std::chrono::duration<double>(sim_seconds / config_.speed);
  const double fail_at = fault ? fault->at : 2.0;
  const auto start = std::chrono::steady_clock::now();
  double done = wall.count() > 0 ? 0.0 : 1.0;
  while (true) {
    if (wall.count() > 0) {
      done = std::min(1.0, (std::chrono::steady_clock::now() - start) / wall);
    }
    // A fault strikes at its fraction exactly, whatever the sleep granularity.
    if (fault && done >= fail_at) done = fail_at;
    progress(static_cast<float>(done));
    if (fault && done >= fail_at) {
      spdlog::info("sim {}: injected fault in {} (execution {}): {}", config_.robot_id, spec.name,
                   execution, fault->reason);
      return StepOutcome::failed(fmt::format("injected fault: {}", fault->reason));
    }
    if (stop.stop_requested()) {
      if (effects.moves_base && !effects.changes.robots.empty()) {
        // The base stays where it stopped.
        msg::WorldState partial;
        partial.robots = effects.changes.robots;
        partial.robots[0].base_pose =
            interpolate(effects.base_start, effects.changes.robots[0].base_pose, done);
        (void)link_.report(partial, config_.report_timeout);
      }
      return StepOutcome::canceled(fmt::format("stopped at {:.0f}%", done * 100));
    }
    if (done >= 1.0) break;
    const auto left = wall - (std::chrono::steady_clock::now() - start);
    std::this_thread::sleep_for(
        std::clamp(std::chrono::duration_cast<std::chrono::nanoseconds>(left),
                   std::chrono::nanoseconds(0), std::chrono::nanoseconds(10'000'000)));
  }
  msg::WorldDependency effect;
  if (!effects.changes.objects.empty() || !effects.changes.robots.empty()) {
    auto reported = link_.report(effects.changes, config_.report_timeout);
    if (reported.sent) effect = std::move(*reported.sent);
    if (!reported.reflected) {
      spdlog::warn("sim {}: the simulator did not reflect the effects of {} within {} ms",
                   config_.robot_id, spec.name, config_.report_timeout.count());
    }
  }
  return StepOutcome::succeeded(effects.outcome.outcome, std::move(effect));
}

}  // namespace kvp::drivers::sim
