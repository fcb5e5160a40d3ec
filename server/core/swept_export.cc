#include "server/core/swept_export.h"

#include <fmt/format.h>

#include "geometry/export.h"
#include "geometry/motion/base_planner.h"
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
    const std::string name = swept_name(pm.revision, pm.step);
    // A base-only motion sweeps nothing of the arm (an empty set): the picture's robot is the
    // world's, not drawn again at each step.
    auto swept = sweep_motion(model, *robot.geometry, robot.park, pm.motion, name);
    if (!swept) return std::unexpected(swept.error());
    if (swept->empty()) continue;
    nodes.push_back({name, -1, g::Pose::Identity(), std::move(*swept), g::Role::kSwept});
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
