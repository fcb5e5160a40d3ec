// One call from two configurations to an executable, checked arm motion: plan (OMPL), time
// parameterisation (trajectory.h), conservative swept-volume check (swept_check.h).
//
// When the swept volume of a planned path touches the scene (a thin obstacle slipped between
// two checked configurations), the call plans again with half the check step, up to
// ArmMotionOptions::max_attempts times; if every path fails the status is
// kSweptVolumeCollision. So a kSolved motion has passed the swept-volume check.
//
// Example:
//   RobotCollisionChecker checker(geometry, &scene, X_WB);
//   auto motion = plan_arm_motion(chain, checker, q_now, q_grasp);
//   if (motion && motion->status == PlanStatus::kSolved)
//     send(motion->trajectory.sample_at_rate(50.0));
//
// Thread safety: reentrant (see plan_arm_path and check_swept_path).
#pragma once

#include <Eigen/Core>
#include <string>

#include "geometry/error.h"
#include "geometry/motion/arm_planner.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/swept_check.h"
#include "geometry/motion/trajectory.h"

namespace kvp::geometry {

struct ArmMotionOptions {
  PlanOptions plan;
  TimingOptions timing;
  SweptCheckOptions swept;
  bool check_swept = true;  ///< run the swept-volume check on the final path
  int max_attempts = 3;     ///< plans tried when the swept check fails (>= 1)
};

struct ArmMotion {
  PlanStatus status = PlanStatus::kTimeout;
  ArmPlan plan;           ///< the last plan (its path when solved)
  Trajectory trajectory;  ///< when solved
  bool swept_checked = false;
  bool swept_certified = false;  ///< the last check was proven by clearance (no hulls built)
  int attempts = 0;
  std::string swept_body;      ///< for kSweptVolumeCollision: the body and the scene object
  std::string swept_object;    ///< of the last failing check
  double planning_time = 0.0;  ///< s, all attempts, planning + simplification
  double swept_time = 0.0;     ///< s, all swept-volume checks
};

/// Errors: those of plan_arm_path, time_parameterize and check_swept_path; max_attempts < 1.
Result<ArmMotion> plan_arm_motion(const KinematicChain& chain, const RobotCollisionChecker& checker,
                                  const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                  const ArmMotionOptions& options = {});

}  // namespace kvp::geometry
