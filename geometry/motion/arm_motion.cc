#include "geometry/motion/arm_motion.h"

#include <chrono>

namespace kvp::geometry {

Result<ArmMotion> plan_arm_motion(const KinematicChain& chain, const RobotCollisionChecker& checker,
                                  const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                  const ArmMotionOptions& options) {
  if (options.max_attempts < 1) {
    return make_error(ErrorCode::kInvalidArgument, "plan_arm_motion: max_attempts must be >= 1");
  }
  ArmMotion motion;
  PlanOptions plan_options = options.plan;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    ++motion.attempts;
    auto plan = plan_arm_path(chain, q_start, q_goal, checker, plan_options);
    if (!plan) return std::unexpected(plan.error());
    motion.planning_time += plan->planning_time + plan->simplify_time;
    motion.plan = std::move(*plan);
    motion.status = motion.plan.status;
    if (motion.status != PlanStatus::kSolved) return motion;
    if (options.check_swept) {
      const auto t0 = std::chrono::steady_clock::now();
      auto swept = check_swept_path(checker, motion.plan.path, options.swept);
      motion.swept_time +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!swept) return std::unexpected(swept.error());
      motion.swept_checked = true;
      motion.swept_certified = swept->certified;
      if (!swept->collision_free) {
        motion.status = PlanStatus::kSweptVolumeCollision;
        motion.swept_body = swept->body;
        motion.swept_object = swept->object;
        // A finer check step keeps the next path away from what slipped between samples.
        plan_options.max_check_step /= 2.0;
        continue;
      }
    }
    auto trajectory = time_parameterize(chain.model(), motion.plan.path, options.timing);
    if (!trajectory) return std::unexpected(trajectory.error());
    motion.trajectory = std::move(*trajectory);
    return motion;
  }
  return motion;
}

}  // namespace kvp::geometry
