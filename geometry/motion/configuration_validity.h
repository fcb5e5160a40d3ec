// The one question IK and planning ask of the world: is this configuration allowed?
#pragma once

#include <Eigen/Core>

namespace kvp::geometry {

/// Decides whether a full robot configuration (RobotModel::dof() entries, SI units) is valid,
/// e.g. collision-free against a scene and itself (RobotCollisionChecker).
/// The implementation must be thread safe: planners may call is_valid concurrently.
class ConfigurationValidity {
 public:
  virtual ~ConfigurationValidity() = default;
  virtual bool is_valid(const Eigen::VectorXd& q) const = 0;
};

/// Every configuration is valid (kinematics only).
class AlwaysValid final : public ConfigurationValidity {
 public:
  bool is_valid(const Eigen::VectorXd&) const override { return true; }
};

}  // namespace kvp::geometry
