#include "server/core/scene_export.h"

#include <fmt/format.h>

#include <algorithm>

#include "geometry/motion/base_planner.h"
#include "geometry/motion/kinematics.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/swept_check.h"

namespace kvp::server::core {

namespace g = kvp::geometry;

void append_scene(const g::Scene& scene, std::vector<g::ExportNode>& nodes) {
  for (const auto& name : scene.names()) {
    g::ExportNode n;
    n.name = name;
    n.set = *scene.find(name);
    n.role = *scene.role(name);
    nodes.push_back(std::move(n));
  }
}

std::expected<void, std::string> append_robot(const SceneRobot& robot,
                                              std::vector<g::ExportNode>& nodes) {
  if (robot.model == nullptr || robot.geometry == nullptr) {
    return std::unexpected(fmt::format("robot '{}': no model", robot.id));
  }
  const g::RobotModel& model = *robot.model;
  if (robot.q.size() != model.dof()) {
    return std::unexpected(fmt::format("robot '{}': {} joint values for {} movable joints",
                                       robot.id, robot.q.size(), model.dof()));
  }
  if (auto ok = model.check_configuration(robot.q, 1e-6); !ok) {
    return std::unexpected(fmt::format("robot '{}': {}", robot.id, ok.error().message));
  }
  if (!robot.X_WB.matrix().allFinite()) {
    return std::unexpected(fmt::format("robot '{}': non-finite base pose", robot.id));
  }
  const int base = static_cast<int>(nodes.size());
  nodes.push_back({fmt::format("robot:{}", robot.id), -1, robot.X_WB, {}, g::Role::kRobot});
  // Links are children of the robot node, not of each other: X_BL from forward kinematics is
  // what a viewer shows on picking a link, and the tree stays one level deep whatever the URDF.
  const std::vector<g::Pose> X_BL = g::forward_kinematics(model, robot.q);
  for (size_t l = 0; l < X_BL.size(); ++l) {
    g::ExportNode n;
    n.name = model.link(static_cast<int>(l)).name;
    n.parent = base;
    n.X_PN = X_BL[l];
    n.set = robot.geometry->link_set(static_cast<int>(l));
    n.role = g::Role::kRobot;
    nodes.push_back(std::move(n));
  }
  return {};
}

std::expected<g::ConvexSet, std::string> sweep_motion(const g::RobotModel& model,
                                                      const g::RobotGeometry& geometry,
                                                      const Eigen::VectorXd& q_rest,
                                                      const MotionPayload& m,
                                                      const std::string& label) {
  std::vector<int> entries;
  for (const std::string& name : m.joint_names) {
    const auto j = model.find_joint(name);
    if (!j || model.joint(*j).q_index < 0) {
      return std::unexpected(fmt::format("{}: no movable joint '{}' in the model", label, name));
    }
    entries.push_back(model.joint(*j).q_index);
  }
  std::vector<Eigen::VectorXd> configurations;
  for (size_t p = 0; p < m.arm.size(); ++p) {
    if (m.arm[p].q.size() != entries.size()) {
      return std::unexpected(fmt::format("{}: point {} has {} values for {} joints", label, p,
                                         m.arm[p].q.size(), entries.size()));
    }
    Eigen::VectorXd q = q_rest;
    for (size_t k = 0; k < entries.size(); ++k) q[entries[k]] = m.arm[p].q[k];
    if (auto ok = model.check_configuration(q, 1e-6); !ok) {
      return std::unexpected(fmt::format("{}: point {}: {}", label, p, ok.error().message));
    }
    configurations.push_back(std::move(q));
  }
  if (configurations.size() < 2) return g::ConvexSet{};
  const g::Pose X_WB = g::to_pose(g::Se2Pose{m.base_goal.x, m.base_goal.y, m.base_goal.yaw});
  g::RobotCollisionChecker checker(geometry, nullptr, X_WB);  // the volume only, no scene
  g::SweptCheckOptions options;
  options.certify = false;  // the hulls are the point
  auto swept = g::check_swept_path(checker, configurations, options);
  if (!swept) return std::unexpected(fmt::format("{}: {}", label, swept.error().message));
  return swept->volume.set;
}

std::string swept_name(unsigned revision, unsigned step) {
  return fmt::format("swept r{}-s{}", revision, step);
}

std::expected<Eigen::VectorXd, std::string> configuration_from(
    const g::RobotModel& model, const std::vector<std::string>& joint_names,
    const std::vector<double>& joint_positions) {
  if (joint_names.size() != joint_positions.size()) {
    return std::unexpected(
        fmt::format("{} joint names for {} positions", joint_names.size(), joint_positions.size()));
  }
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) q[i] = std::clamp(0.0, lower[i], upper[i]);
  for (size_t k = 0; k < joint_names.size(); ++k) {
    const auto j = model.find_joint(joint_names[k]);
    if (!j || model.joint(*j).q_index < 0) {
      return std::unexpected(fmt::format("no movable joint '{}' in the model", joint_names[k]));
    }
    q[model.joint(*j).q_index] = joint_positions[k];
  }
  return q;
}

}  // namespace kvp::server::core
