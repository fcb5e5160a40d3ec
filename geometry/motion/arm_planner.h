// Joint-space path planning for one kinematic chain with OMPL.
//
// The state space is the chain's movable joints as a real vector bounded by the joint limits
// (a continuous joint is planned on [-pi, pi] without wrap-around). A state is valid when the
// full configuration (the chain's joints from the state, every other joint from q_start) passes
// the ConfigurationValidity, typically a RobotCollisionChecker with the scene, self-collision and
// held objects. Motions are checked at steps of at most PlanOptions::max_check_step (OMPL's
// DiscreteMotionValidator, resolution relative to the space's extent). The path is shortened
// when asked (greedy shortcuts between waypoints joined by valid straight motions).
//
// Cancellation and time: OMPL's PlannerTerminationCondition combining a timer with the cancel
// flag; both are statuses, not errors.
//
// Example:
//   RobotCollisionChecker checker(geometry, &scene, X_WB);
//   auto plan = plan_arm_path(chain, q_start, q_goal, checker);
//   if (plan && plan->status == PlanStatus::kSolved) execute(plan->path);
//
// Thread safety: reentrant; OMPL's random generators are seeded by OMPL (process-wide), so
// repeated calls give different, equally valid paths. OMPL's messages go to spdlog's default
// logger (ompl_logging.h: its info lines at debug).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/error.h"
#include "geometry/motion/configuration_validity.h"
#include "geometry/motion/kinematics.h"
#include "geometry/motion/planning_types.h"

namespace kvp::geometry {

struct ArmPlan {
  PlanStatus status = PlanStatus::kTimeout;
  /// Full configurations from start to goal (empty unless solved); consecutive waypoints are
  /// joined by straight lines in joint space, each checked at max_check_step.
  std::vector<Eigen::VectorXd> path;
  double planning_time = 0.0;         ///< s
  double simplify_time = 0.0;         ///< s
  std::uint64_t validity_checks = 0;  ///< configurations checked (planning and simplifying)
  std::uint64_t planner_checks = 0;   ///< of which before simplification
  std::size_t waypoints_before_simplification = 0;
};

/// Errors: start or goal of the wrong size, non-finite or outside the joint limits (naming the
/// joint), non-positive time limit or check step. Joints off the chain are taken from q_start.
Result<ArmPlan> plan_arm_path(const KinematicChain& chain, const Eigen::VectorXd& q_start,
                              const Eigen::VectorXd& q_goal, const ConfigurationValidity& validity,
                              const PlanOptions& options = {});

}  // namespace kvp::geometry
