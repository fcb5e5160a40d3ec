// Inverse kinematics as a bounded nonlinear least-squares problem (Ceres), several seeds.
//
// Targets are tool-frame poses X_BT in the robot base frame B (for a mobile robot, convert a
// world target with X_WB^-1 first). Three kinds:
//  - position: p_BT only (3 residuals);
//  - position and approach direction: p_BT and the tool frame's z axis (the 5-DoF Katana's
//    task: 3 + 2 independent constraints);
//  - full pose: p_BT and the tool frame's orientation (the 7-DoF arm).
// Joint limits are Ceres parameter bounds; joints off the chain keep their values from the seed
// configuration. Seeds: the given configuration first, then uniform samples within the limits
// from a local std::mt19937_64 seeded with IkOptions::rng_seed, so equal calls give equal results.
// The first seed that converges within tolerance (and, with a ConfigurationValidity, is valid)
// is returned.
//
// Example:
//   auto chain = KinematicChain::create(model, "arm");
//   IkTarget target = IkTarget::position_approach(p_BT, approach_B);
//   auto result = solve_ik(*chain, target, model.home_configuration(), {}, &collision_checker);
//   if (result && result->status == IkStatus::kSolved) use(result->q);
//
// Thread safety: solve_ik is reentrant; the chain, the seed and the validity checker are only
// read (the checker must be thread safe itself, see ConfigurationValidity).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

#include "geometry/error.h"
#include "geometry/motion/configuration_validity.h"
#include "geometry/motion/kinematics.h"
#include "geometry/pose.h"

namespace kvp::geometry {

struct IkTarget {
  enum class Kind { kPosition, kPositionApproach, kPose };
  Kind kind = Kind::kPose;
  /// Target tool pose in B; for kPosition only the translation is used, for kPositionApproach
  /// the translation and the z axis of the rotation.
  Pose X_BT = Pose::Identity();

  static IkTarget position(const Eigen::Vector3d& p_BT);
  /// `approach_B` need not be unit length (it is normalised); it must not be zero.
  static IkTarget position_approach(const Eigen::Vector3d& p_BT, const Eigen::Vector3d& approach_B);
  static IkTarget pose(const Pose& X_BT);
};

struct IkOptions {
  int max_seeds = 16;                ///< attempts, the first from the given configuration
  std::uint64_t rng_seed = 1;        ///< seeds the local generator of the random restarts
  int max_iterations = 50;           ///< Ceres iterations per seed
  double position_tolerance = 1e-4;  ///< m, accepted distance of the tool origin to the target
  double angle_tolerance = 1e-3;     ///< rad, accepted angle of the approach / orientation error
  double orientation_weight = 0.1;   ///< m: residual weight of direction errors vs metres
};

enum class IkStatus {
  kSolved,       ///< within tolerance (and valid, if a checker was given)
  kUnreachable,  ///< no seed converged within tolerance: the pose is out of reach or limits
  kInCollision,  ///< some seeds converged but every solution was rejected by the checker
};

std::string_view to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::kUnreachable;
  /// Full configuration: the solution when solved, else the best (least cost) attempt.
  Eigen::VectorXd q;
  double position_error = 0.0;  ///< m, |p(q) - p_target|
  double angle_error = 0.0;     ///< rad (0 for position targets)
  int seeds_tried = 0;
  int iterations = 0;            ///< Ceres iterations over all seeds
  int collision_rejections = 0;  ///< converged solutions the checker rejected
};

/// Errors (not statuses): `q_seed` of the wrong size, non-finite or outside the joint limits
/// (kInvalidArgument naming the joint); a non-finite target or zero approach vector.
Result<IkResult> solve_ik(const KinematicChain& chain, const IkTarget& target,
                          const Eigen::VectorXd& q_seed, const IkOptions& options = {},
                          const ConfigurationValidity* validity = nullptr);

}  // namespace kvp::geometry
