#include "server/core/swept_export.h"

#include <fmt/format.h>

#include "geometry/export.h"
#include "geometry/motion/base_planner.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/swept_check.h"

namespace kvp::server::core {

namespace g = kvp::geometry;

std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const g::Scene& scene,
                                                    const std::vector<MotionPayload>& motions,
                                                    const std::string& path) {
  const g::RobotModel& model = *robot.model;
  auto format = g::export_format_for(path);
  if (!format) return std::unexpected(fmt::format("{}: {}", path, format.error().message));
  std::vector<g::ExportItem> extra;
  for (size_t i = 0; i < motions.size(); ++i) {
    const MotionPayload& m = motions[i];
    const std::string label = fmt::format("motion {}", i);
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
    if (configurations.empty()) configurations.push_back(robot.park);
    const g::Pose X_WB = g::to_pose(g::Se2Pose{m.base_goal.x, m.base_goal.y, m.base_goal.yaw});
    // No scene: the volume only, nothing to check it against here.
    g::RobotCollisionChecker checker(*robot.geometry, nullptr, X_WB);
    if (configurations.size() > 1) {
      g::SweptCheckOptions options;
      options.certify = false;  // the hulls are the point
      auto swept = g::check_swept_path(checker, configurations, options);
      if (!swept) return std::unexpected(fmt::format("{}: {}", label, swept.error().message));
      if (!swept->volume.set.empty()) {
        extra.push_back({fmt::format("motion{}_swept", i), swept->volume.set, g::Role::kSwept});
      }
    }
    std::vector<g::ConvexSet> placed;
    robot.geometry->place(X_WB, configurations.back(), placed);
    for (int l : robot.geometry->links_with_geometry()) {
      extra.push_back(
          {fmt::format("motion{}_{}", i, model.link(l).name), placed[l], g::Role::kRobot});
    }
  }
  if (auto ok = g::export_scene(scene, path, *format, extra); !ok) {
    return std::unexpected(fmt::format("{}: {}", path, ok.error().message));
  }
  return {};
}

std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const StackingWorld& world,
                                                    const knowledge::KnowledgeState& s,
                                                    const std::vector<MotionPayload>& motions,
                                                    const std::string& path) {
  const g::Scene scene = world.scene(s);
  return write_plan_volumes(robot, scene, motions, path);
}

}  // namespace kvp::server::core
