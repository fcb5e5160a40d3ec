#include "geometry/pose.h"

#include <fmt/format.h>

#include <cmath>

namespace kvp::geometry {

Result<Pose> make_pose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation,
                       double tolerance) {
  if (!translation.allFinite()) {
    return make_error(ErrorCode::kNonFinite, "pose translation has NaN or infinite coordinates");
  }
  if (!rotation.coeffs().allFinite()) {
    return make_error(ErrorCode::kNonFinite, "pose quaternion has NaN or infinite coefficients");
  }
  const double n = rotation.norm();
  if (!(std::abs(n - 1.0) <= tolerance)) {
    return make_error(
        ErrorCode::kNonUnitQuaternion,
        fmt::format("quaternion norm is {:.9g}, expected 1 within {:g}", n, tolerance));
  }
  Pose pose = Pose::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

Pose make_translation(double x, double y, double z) {
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

Result<Pose> validate_pose(const Pose& pose) {
  if (!pose.matrix().allFinite()) {
    return make_error(ErrorCode::kNonFinite, "pose has NaN or infinite entries");
  }
  const Eigen::Matrix3d r = pose.linear();
  const double orth = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (orth > 1e-6) {
    return make_error(ErrorCode::kInvalidPose,
                      fmt::format("rotation is not orthonormal (|R^T R - I| = {:.3g})", orth));
  }
  if (r.determinant() < 0) {
    return make_error(ErrorCode::kInvalidPose, "rotation is a reflection (det R = -1)");
  }
  const Eigen::RowVector4d bottom = pose.matrix().row(3);
  if ((bottom - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12) {
    return make_error(ErrorCode::kInvalidPose, "pose matrix bottom row is not [0 0 0 1]");
  }
  return pose;
}

}  // namespace kvp::geometry
