#include "server/core/scene_picture.h"

#include <fmt/format.h>

#include "geometry/motion/base_planner.h"
#include "geometry/motion/urdf_loader.h"
#include "geometry/shapes.h"
#include "server/core/scene_export.h"

namespace kvp::server::core {

namespace g = kvp::geometry;

std::expected<ModelSet, std::string> ModelSet::load(const std::vector<std::string>& urdf_paths) {
  ModelSet out;
  for (const auto& path : urdf_paths) {
    auto model = g::load_robot_model(path);
    if (!model) return std::unexpected(fmt::format("{}: {}", path, model.error().message));
    Model m;
    m.path = path;
    m.model = std::make_unique<g::RobotModel>(std::move(*model));
    auto geometry = g::RobotGeometry::create(*m.model);
    if (!geometry) return std::unexpected(fmt::format("{}: {}", path, geometry.error().message));
    m.geometry = std::make_unique<g::RobotGeometry>(std::move(*geometry));
    out.models_.push_back(std::move(m));
  }
  return out;
}

const ModelSet::Model* ModelSet::match(const std::vector<std::string>& joint_names) const {
  if (joint_names.empty()) return models_.size() == 1 ? &models_[0] : nullptr;
  for (const auto& m : models_) {
    bool all = true;
    for (const auto& name : joint_names) {
      const auto j = m.model->find_joint(name);
      all = all && j && m.model->joint(*j).q_index >= 0;
    }
    if (all) return &m;
  }
  return nullptr;
}

PictureNodes picture_nodes(const WorldPicture& world, const ModelSet& models,
                           const SupportOptions& options) {
  PictureNodes out;
  out.tables = infer_support_tables(world.objects, world.locations, options);
  for (const auto& t : out.tables) {
    auto box = g::make_box(t.half_extents);
    if (!box) {
      out.skipped.push_back(fmt::format("{}: {}", t.name, box.error().message));
      continue;
    }
    g::Pose X_WT = g::Pose::Identity();
    X_WT.translation() = t.center;
    out.nodes.push_back({t.name, -1, X_WT, g::ConvexSet({*box}), g::Role::kStatic});
  }
  for (const auto& o : world.objects) {
    // The object's frame is its pose: a viewer picking it reads where the world puts it.
    g::ConvexSet local = o.set;
    (void)local.set_pose(g::Pose::Identity());
    out.nodes.push_back({o.name, -1, o.set.pose(), std::move(local), g::Role::kMovable});
  }
  for (const auto& r : world.robots) {
    const ModelSet::Model* m = models.match(r.joint_names);
    if (m == nullptr) {
      out.skipped.push_back(fmt::format("robot '{}': no loaded model has its joints ({})", r.id,
                                        fmt::join(r.joint_names, ", ")));
      continue;
    }
    auto q = configuration_from(*m->model, r.joint_names, r.joint_positions);
    if (!q) {
      out.skipped.push_back(fmt::format("robot '{}': {}", r.id, q.error()));
      continue;
    }
    const g::Pose X_WB = g::to_pose(g::Se2Pose{r.base.x, r.base.y, r.base.yaw});
    std::vector<g::ExportNode> robot_nodes;
    if (auto ok = append_robot({r.id, m->model.get(), m->geometry.get(), X_WB, *q}, robot_nodes);
        !ok) {
      out.skipped.push_back(ok.error());
      continue;
    }
    out.robots.push_back({r.id, m, *q, r.base});
    const int offset = static_cast<int>(out.nodes.size());
    for (auto& n : robot_nodes) {
      if (n.parent >= 0) n.parent += offset;
      out.nodes.push_back(std::move(n));
    }
  }
  return out;
}

void append_plan_sweeps(PictureNodes& picture, const std::vector<StepMotion>& motions) {
  for (const StepMotion& sm : motions) {
    const std::string name = swept_name(sm.revision, sm.step);
    const DrawnRobot* robot = nullptr;
    for (const auto& r : picture.robots) {
      if (r.id == sm.robot_id || (sm.robot_id.empty() && picture.robots.size() == 1)) robot = &r;
    }
    if (robot == nullptr) {
      picture.skipped.push_back(
          fmt::format("{}: robot '{}' is not in the picture", name, sm.robot_id));
      continue;
    }
    MotionPayload m = sm.motion;
    if (!sm.has_base) m.base_goal = robot->base;
    auto swept = sweep_motion(*robot->model->model, *robot->model->geometry, robot->q, m, name);
    if (!swept) {
      picture.skipped.push_back(swept.error());
      continue;
    }
    if (swept->empty()) continue;
    picture.nodes.push_back({name, -1, g::Pose::Identity(), std::move(*swept), g::Role::kSwept});
  }
}

}  // namespace kvp::server::core
