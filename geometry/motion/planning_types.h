// Options and outcomes shared by the arm (joint space) and base (SE(2)) planners.
#pragma once

#include <atomic>
#include <cstdint>
#include <string_view>

namespace kvp::geometry {

/// OMPL geometric planners offered; RRTConnect is the default.
enum class PlannerType { kRRTConnect, kRRT, kRRTstar, kPRM, kKPIECE1, kBKPIECE1, kLBKPIECE1 };

std::string_view to_string(PlannerType type);

struct PlanOptions {
  PlannerType planner = PlannerType::kRRTConnect;
  double time_limit = 1.0;  ///< s, for planning (simplification has its own budget)
  /// Largest joint-space step between two validity checks along a motion (rad or m for the arm;
  /// for the base, metres of the SE(2) distance, in which yaw counts as metres).
  double max_check_step = 0.02;
  bool simplify = true;
  double simplify_time_limit = 0.02;  ///< s
  /// RRT-family range (longest edge added at once); 0 lets OMPL choose.
  double range = 0.0;
  /// Seed of the state sampler's random numbers (OMPL's process-wide seed is not used): equal
  /// calls give equal paths as long as the time limit does not cut the search short.
  std::uint32_t seed = 1;
  /// Try the straight motion from start to goal first (checked every max_check_step); when it
  /// is valid, the path is [start, goal] and no planner runs.
  bool try_direct = false;
  /// Checked between planner iterations; setting it makes the call return kCancelled soon.
  /// Not owned; must outlive the call.
  const std::atomic<bool>* cancel = nullptr;
};

enum class PlanStatus {
  kSolved,         ///< an exact, valid path from start to goal
  kInvalidStart,   ///< the start configuration is invalid (in collision)
  kInvalidGoal,    ///< the goal configuration is invalid (in collision)
  kTimeout,        ///< no path within the time limit (also when none exists: OMPL's planners
                   ///< cannot prove infeasibility)
  kCancelled,      ///< the cancel flag was set before a path was found
  kPlannerFailed,  ///< OMPL reported a crash or an abort
  /// plan_arm_motion only: every path found failed the conservative swept-volume check.
  kSweptVolumeCollision,
};

std::string_view to_string(PlanStatus status);

}  // namespace kvp::geometry

namespace kvp::geometry {

/// Kept for existing callers: the same as route_ompl_messages() (ompl_logging.h), which the
/// planners call themselves; OMPL's informational lines then go to spdlog at debug.
void quiet_ompl_logging();

}  // namespace kvp::geometry
