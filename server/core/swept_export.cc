#include "server/core/swept_export.h"

#include <fmt/format.h>

#include "geometry/export.h"
#include "geometry/motion/base_planner.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/swept_check.h"
#include "server/core/scene_export.h"

namespace kvp::server::core {

namespace g = kvp::geometry;

std::expected<std::vector<PlanMotion>, std::string> plan_motions(const std::vector<Node>& nodes,
                                                                 unsigned revision) {
  std::vector<PlanMotion> out;
  for (const Node& n : nodes) {
    if (n.kind != Node::Kind::kAction) continue;
    for (const std::string& payload : n.payloads) {
      if (!is_motion_payload(payload)) continue;
      auto m = decode_motion(payload);
      if (!m)
        return std::unexpected(fmt::format("step r{}:{}: {}", revision, n.step_id, m.error()));
      out.push_back({revision, n.step_id, std::move(*m)});
    }
  }
  return out;
}

namespace {

// The motion's configurations over the whole model (park where it names no joint).
std::expected<std::vector<Eigen::VectorXd>, std::string> configurations_of(
    const GeometricRobot& robot, const MotionPayload& m, const std::string& label) {
  const g::RobotModel& model = *robot.model;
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
    Eigen::VectorXd q = robot.park;
    for (size_t k = 0; k < entries.size(); ++k) q[entries[k]] = m.arm[p].q[k];
    if (auto ok = model.check_configuration(q, 1e-6); !ok) {
      return std::unexpected(fmt::format("{}: point {}: {}", label, p, ok.error().message));
    }
    configurations.push_back(std::move(q));
  }
  return configurations;
}

}  // namespace

std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const g::Scene& scene,
                                                    const std::vector<PlanMotion>& motions,
                                                    const RobotPlacement& placement,
                                                    const std::string& path) {
  const g::RobotModel& model = *robot.model;
  auto format = g::export_format_for(path);
  if (!format) return std::unexpected(fmt::format("{}: {}", path, format.error().message));
  std::vector<g::ExportNode> nodes;
  append_scene(scene, nodes);

  Eigen::VectorXd q = robot.park;
  for (size_t k = 0; k < placement.joint_names.size(); ++k) {
    const auto j = model.find_joint(placement.joint_names[k]);
    if (!j || model.joint(*j).q_index < 0 || k >= placement.joint_positions.size()) {
      return std::unexpected(fmt::format("robot '{}': no movable joint '{}' in the model",
                                         placement.id, placement.joint_names[k]));
    }
    q[model.joint(*j).q_index] = placement.joint_positions[k];
  }
  const g::Pose X_WB =
      g::to_pose(g::Se2Pose{placement.base.x, placement.base.y, placement.base.yaw});
  if (auto ok = append_robot({placement.id, &model, robot.geometry.get(), X_WB, q}, nodes); !ok) {
    return std::unexpected(ok.error());
  }

  for (const PlanMotion& pm : motions) {
    const MotionPayload& m = pm.motion;
    const std::string name = swept_name(pm.revision, pm.step);
    auto configurations = configurations_of(robot, m, name);
    if (!configurations) return std::unexpected(configurations.error());
    // A base-only motion sweeps nothing of the arm: the robot there is not drawn again (the
    // picture's robot is the world's), its arm volume would be a single pose.
    if (configurations->size() < 2) continue;
    const g::Pose X_WBm = g::to_pose(g::Se2Pose{m.base_goal.x, m.base_goal.y, m.base_goal.yaw});
    g::RobotCollisionChecker checker(*robot.geometry, nullptr, X_WBm);  // the volume only
    g::SweptCheckOptions options;
    options.certify = false;  // the hulls are the point
    auto swept = g::check_swept_path(checker, *configurations, options);
    if (!swept) return std::unexpected(fmt::format("{}: {}", name, swept.error().message));
    if (swept->volume.set.empty()) continue;
    nodes.push_back({name, -1, g::Pose::Identity(), swept->volume.set, g::Role::kSwept});
  }
  if (auto ok = g::export_nodes(nodes, path, *format); !ok) {
    return std::unexpected(fmt::format("{}: {}", path, ok.error().message));
  }
  return {};
}

std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const StackingWorld& world,
                                                    const knowledge::KnowledgeState& s,
                                                    const std::vector<PlanMotion>& motions,
                                                    const RobotPlacement& placement,
                                                    const std::string& path) {
  const g::Scene scene = world.scene(s);
  return write_plan_volumes(robot, scene, motions, placement, path);
}

}  // namespace kvp::server::core
