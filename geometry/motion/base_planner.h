// Planning the mobile base in SE(2) (x, y, yaw) with OMPL, the arm held at a fixed
// configuration.
//
// The base pose is X_WB, the pose of the robot base frame B (RobotModel's root link) in the
// world W: a translation (x, y, 0) and a rotation by yaw about the world z axis. Validity comes
// from a BasePoseValidity, typically RobotBaseValidity (the whole robot's convex sets at X_WB
// against the scene). Distances in SE(2) follow OMPL: translation in metres plus yaw in radians
// (weight 1).
//
// Thread safety: reentrant; BasePoseValidity implementations must be thread safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/error.h"
#include "geometry/motion/planning_types.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/pose.h"

namespace kvp::geometry {

struct Se2Pose {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad
};

/// X_WB of an SE(2) base pose.
Pose to_pose(const Se2Pose& pose);

class BasePoseValidity {
 public:
  virtual ~BasePoseValidity() = default;
  virtual bool is_valid(const Se2Pose& pose) const = 0;
};

/// The robot at base pose X_WB with the arm at `q` (a full configuration), checked by a
/// RobotCollisionChecker (scene, self, held objects). Refers to the checker (not owned).
class RobotBaseValidity final : public BasePoseValidity {
 public:
  RobotBaseValidity(const RobotCollisionChecker& checker, Eigen::VectorXd q)
      : checker_(checker), q_(std::move(q)) {}
  bool is_valid(const Se2Pose& pose) const override {
    return checker_.is_valid_at(to_pose(pose), q_);
  }

 private:
  const RobotCollisionChecker& checker_;
  Eigen::VectorXd q_;
};

/// Rectangle the base origin must stay in (m).
struct Workspace2d {
  double min_x = -5.0, max_x = 5.0;
  double min_y = -5.0, max_y = 5.0;
};

struct BasePlan {
  PlanStatus status = PlanStatus::kTimeout;
  std::vector<Se2Pose> path;  ///< start to goal, empty unless solved; yaw in (-pi, pi]
  double planning_time = 0.0;
  double simplify_time = 0.0;
  std::uint64_t validity_checks = 0;
};

/// The path as (x, y, yaw) vectors with yaw unwrapped (consecutive yaws differ by at most pi),
/// for time_parameterize with the base's limits (m/s, rad/s and their accelerations).
std::vector<Eigen::VectorXd> to_vectors(const std::vector<Se2Pose>& path);

/// Errors: non-finite poses, start or goal outside the workspace, an empty workspace, bad
/// options.
Result<BasePlan> plan_base_path(const Se2Pose& start, const Se2Pose& goal,
                                const Workspace2d& workspace, const BasePoseValidity& validity,
                                const PlanOptions& options = {});

}  // namespace kvp::geometry
