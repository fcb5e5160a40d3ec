// Forward kinematics and Jacobians of a RobotModel (Eigen).
//
// Poses are in the robot base frame B (the root link's frame): X_BL for link L. For a mobile
// robot the world pose of a link is X_WB * X_BL with X_WB from the caller.
// Jacobians use spatial velocity order [omega; v] (Drake's convention): rows 0-2 are the angular
// velocity of the tip frame, rows 3-5 the linear velocity of the tip frame's origin, both
// expressed in B; one column per movable joint of the chain.
//
// Example:
//   auto chain = kvp::geometry::KinematicChain::create(model, "arm");
//   Pose X_BT = chain->tip_pose(q);
//   Eigen::MatrixXd J = chain->jacobian(q);  // 6 x chain->dof()
//
// Thread safety: all functions are pure; a KinematicChain is immutable. A KinematicChain
// refers to its RobotModel, which must outlive it (not owned).
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "geometry/error.h"
#include "geometry/motion/robot_model.h"
#include "geometry/pose.h"

namespace kvp::geometry {

/// Pose X_BL of every link (index as in RobotModel::links()) at configuration q.
/// Precondition: q.size() == model.dof() (throws std::invalid_argument otherwise).
std::vector<Pose> forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q);

/// Same, writing into `poses` (resized) to avoid allocation in inner loops.
void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q,
                        std::vector<Pose>& poses);

/// The joints between a base link and a tip link. Joint values not on the chain are taken from
/// the full configuration passed in, so a chain is a view on part of q.
class KinematicChain {
 public:
  /// From a chain named in the model (sidecar `chains:`).
  static Result<KinematicChain> create(const RobotModel& model, std::string_view chain_name);
  /// From two link names; the base link must be an ancestor of the tip link.
  static Result<KinematicChain> create(const RobotModel& model, std::string_view base_link,
                                       std::string_view tip_link);

  const RobotModel& model() const { return *model_; }
  int base_link() const { return base_link_; }
  int tip_link() const { return tip_link_; }
  /// Number of movable joints on the chain.
  int dof() const { return static_cast<int>(q_indices_.size()); }
  /// Configuration entries of the chain's movable joints, base to tip.
  const std::vector<int>& q_indices() const { return q_indices_; }

  /// The chain's part of a full configuration.
  Eigen::VectorXd extract(const Eigen::VectorXd& q) const;
  /// Writes the chain's joint values into a full configuration.
  void insert(const Eigen::VectorXd& q_chain, Eigen::VectorXd& q) const;

  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;

  /// X_BT: tip frame in the robot base frame B, for a full configuration q.
  Pose tip_pose(const Eigen::VectorXd& q) const;
  /// Geometric Jacobian (6 x dof, [omega; v] in B) of the tip frame at full configuration q.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) const;
  /// Both at once (one pass over the chain); `jacobian` is resized.
  Pose tip_pose_and_jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& jacobian) const;

 private:
  KinematicChain() = default;

  const RobotModel* model_ = nullptr;
  int base_link_ = -1;
  int tip_link_ = -1;
  std::vector<int> root_to_tip_joints_;  // every joint from the root link to the tip
  std::vector<int> q_indices_;           // movable joints between base and tip
  int first_chain_joint_ = 0;            // position in root_to_tip_joints_ where the chain starts
};

/// Pose of a joint's child link relative to its parent link at joint position `value`.
Pose joint_transform(const Joint& joint, double value);

}  // namespace kvp::geometry
