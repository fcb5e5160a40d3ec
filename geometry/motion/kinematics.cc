#include "geometry/motion/kinematics.h"

#include <fmt/format.h>
#include <algorithm>
#include <stdexcept>

namespace kvp::geometry {

Pose joint_transform(const Joint& joint, double value) {
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      return joint.X_PJ * Eigen::AngleAxisd(value, joint.axis);
    case JointType::kPrismatic:
      return joint.X_PJ * Eigen::Translation3d(value * joint.axis);
    case JointType::kFixed:
      break;
  }
  return joint.X_PJ;
}

void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q,
                        std::vector<Pose>& poses) {
  if (q.size() != model.dof()) {
    throw std::invalid_argument(
        fmt::format("forward_kinematics: configuration has {} entries, "
                    "robot '{}' has {} movable joints",
                    q.size(), model.name(), model.dof()));
  }
  poses.resize(model.links().size());
  poses[model.root_link()] = Pose::Identity();
  for (int j : model.joints_in_tree_order()) {
    const Joint& joint = model.joint(j);
    const double value = joint.q_index >= 0 ? q[joint.q_index] : 0.0;
    poses[joint.child_link] = poses[joint.parent_link] * joint_transform(joint, value);
  }
}

std::vector<Pose> forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q) {
  std::vector<Pose> poses;
  forward_kinematics(model, q, poses);
  return poses;
}

Result<KinematicChain> KinematicChain::create(const RobotModel& model,
                                              std::string_view chain_name) {
  const ChainSpec* spec = model.find_chain(chain_name);
  if (spec == nullptr) {
    return make_error(ErrorCode::kNotFound,
                      fmt::format("chain '{}' not in robot '{}'", chain_name, model.name()));
  }
  return create(model, spec->base_link, spec->tip_link);
}

Result<KinematicChain> KinematicChain::create(const RobotModel& model, std::string_view base_link,
                                              std::string_view tip_link) {
  auto base = model.link_index(base_link);
  if (!base) return std::unexpected(base.error());
  auto tip = model.link_index(tip_link);
  if (!tip) return std::unexpected(tip.error());

  KinematicChain chain;
  chain.model_ = &model;
  chain.base_link_ = *base;
  chain.tip_link_ = *tip;
  std::vector<int> reversed;
  int link = *tip;
  int base_position = -1;
  while (true) {
    if (link == *base) base_position = static_cast<int>(reversed.size());
    const int j = model.link(link).parent_joint;
    if (j < 0) break;
    reversed.push_back(j);
    link = model.joint(j).parent_link;
  }
  if (base_position < 0) {
    return make_error(
        ErrorCode::kInvalidArgument,
        fmt::format("chain: link '{}' is not an ancestor of link '{}'", base_link, tip_link));
  }
  chain.root_to_tip_joints_.assign(reversed.rbegin(), reversed.rend());
  chain.first_chain_joint_ = static_cast<int>(reversed.size()) - base_position;
  for (size_t i = chain.first_chain_joint_; i < chain.root_to_tip_joints_.size(); ++i) {
    const Joint& joint = model.joint(chain.root_to_tip_joints_[i]);
    if (joint.q_index >= 0) chain.q_indices_.push_back(joint.q_index);
  }
  return chain;
}

Eigen::VectorXd KinematicChain::extract(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = q[q_indices_[i]];
  return out;
}

void KinematicChain::insert(const Eigen::VectorXd& q_chain, Eigen::VectorXd& q) const {
  for (int i = 0; i < dof(); ++i) q[q_indices_[i]] = q_chain[i];
}

Eigen::VectorXd KinematicChain::lower_limits() const { return extract(model_->lower_limits()); }

Eigen::VectorXd KinematicChain::upper_limits() const { return extract(model_->upper_limits()); }

Pose KinematicChain::tip_pose(const Eigen::VectorXd& q) const {
  Pose X = Pose::Identity();
  for (int j : root_to_tip_joints_) {
    const Joint& joint = model_->joint(j);
    X = X * joint_transform(joint, joint.q_index >= 0 ? q[joint.q_index] : 0.0);
  }
  return X;
}

Eigen::MatrixXd KinematicChain::jacobian(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd J;
  tip_pose_and_jacobian(q, J);
  return J;
}

Pose KinematicChain::tip_pose_and_jacobian(const Eigen::VectorXd& q,
                                           Eigen::MatrixXd& jacobian) const {
  if (q.size() != model_->dof()) {
    throw std::invalid_argument(
        fmt::format("KinematicChain: configuration has {} entries, "
                    "robot '{}' has {} movable joints",
                    q.size(), model_->name(), model_->dof()));
  }
  jacobian.setZero(6, dof());
  // Axes and origins of the chain's movable joints in B, then the columns once the tip is known.
  Eigen::Matrix3Xd axes(3, dof());
  Eigen::Matrix3Xd origins(3, dof());
  std::vector<JointType> types(dof());
  Pose X = Pose::Identity();
  int column = 0;
  for (size_t i = 0; i < root_to_tip_joints_.size(); ++i) {
    const Joint& joint = model_->joint(root_to_tip_joints_[i]);
    const double value = joint.q_index >= 0 ? q[joint.q_index] : 0.0;
    if (joint.q_index >= 0 && static_cast<int>(i) >= first_chain_joint_) {
      const Pose X_BJ = X * joint.X_PJ;
      axes.col(column) = X_BJ.linear() * joint.axis;
      origins.col(column) = X_BJ.translation();
      types[column] = joint.type;
      ++column;
    }
    X = X * joint_transform(joint, value);
  }
  const Eigen::Vector3d p_BT = X.translation();
  for (int c = 0; c < dof(); ++c) {
    if (types[c] == JointType::kPrismatic) {
      jacobian.block<3, 1>(3, c) = axes.col(c);
    } else {
      jacobian.block<3, 1>(0, c) = axes.col(c);
      jacobian.block<3, 1>(3, c) = axes.col(c).cross(p_BT - origins.col(c));
    }
  }
  return X;
}

}  // namespace kvp::geometry
