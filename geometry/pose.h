// Poses: rigid transforms in SI units (metres, radians). A pose maps a frame's local
// coordinates into its parent's (normally the world): p_world = pose * p_local.
#pragma once

#include <Eigen/Geometry>

#include "geometry/error.h"

namespace kvp::geometry {

using Pose = Eigen::Isometry3d;

// Tolerance on |q| - 1 accepted by make_pose.
inline constexpr double kQuaternionNormTolerance = 1e-6;

// A pose from a translation and a unit quaternion. NaN/inf give kNonFinite; a quaternion whose
// norm differs from 1 by more than `tolerance` gives kNonUnitQuaternion (it is not silently
// normalised: a caller with a bad quaternion has a bug elsewhere).
Result<Pose> make_pose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation,
                       double tolerance = kQuaternionNormTolerance);

// Translation only.
Pose make_translation(double x, double y, double z);

// Checks that a pose is finite and its linear part a rotation (orthonormal, det +1, within 1e-6).
Result<Pose> validate_pose(const Pose& pose);

}  // namespace kvp::geometry
