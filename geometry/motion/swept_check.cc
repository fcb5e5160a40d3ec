#include "geometry/motion/swept_check.h"

#include <fmt/format.h>

#include <algorithm>

#include "geometry/motion/kinematics.h"

namespace kvp::geometry {

Result<SweptCheckResult> check_swept_path(const RobotCollisionChecker& checker,
                                          const std::vector<Eigen::VectorXd>& path,
                                          const SweptCheckOptions& options) {
  const RobotGeometry& geometry = checker.geometry();
  const RobotModel& model = geometry.model();
  if (path.empty()) {
    return make_error(ErrorCode::kInvalidArgument, "check_swept_path: empty path");
  }
  for (size_t i = 0; i < path.size(); ++i) {
    if (auto ok = model.check_configuration(path[i], 1e-6); !ok) {
      return make_error(ok.error().code,
                        fmt::format("check_swept_path: waypoint {}: {}", i, ok.error().message));
    }
  }
  SweptCheckResult result;
  if (path.size() < 2) return result;

  // Configuration entries that change anywhere along the path.
  std::vector<char> moving(model.dof(), 0);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    for (int k = 0; k < model.dof(); ++k) moving[k] |= path[i][k] != path[i + 1][k];
  }
  // Joints (as configuration entries) from the root to each link, root first.
  auto joints_to = [&](int link) {
    std::vector<int> entries;
    for (int j = model.link(link).parent_joint; j >= 0;
         j = model.link(model.joint(j).parent_link).parent_joint) {
      if (model.joint(j).q_index >= 0) entries.push_back(model.joint(j).q_index);
    }
    std::reverse(entries.begin(), entries.end());
    return entries;
  };
  auto moves = [&](const std::vector<int>& entries) {
    return std::any_of(entries.begin(), entries.end(), [&](int k) { return moving[k] != 0; });
  };

  // Bodies to sweep: moving links with geometry, then held objects on moving links.
  std::vector<ConvexSet> bodies;
  std::vector<int> body_link;
  std::vector<std::string> body_name;
  SweepKinematics kinematics;
  for (int l : geometry.links_with_geometry()) {
    auto entries = joints_to(l);
    if (!moves(entries)) continue;
    bodies.push_back(geometry.link_set(l));
    body_link.push_back(l);
    body_name.push_back(model.link(l).name);
    kinematics.link_joints.push_back(std::move(entries));
  }
  for (const auto& [object, link] : checker.attached()) {
    auto entries = joints_to(link);
    if (!moves(entries)) continue;
    bodies.push_back(object->set);
    body_link.push_back(link);
    body_name.push_back(object->name);
    kinematics.link_joints.push_back(std::move(entries));
  }
  if (bodies.empty()) return result;

  const Pose X_WB = checker.base_pose();
  kinematics.link_poses = [&](const Eigen::VectorXd& q) {
    const std::vector<Pose> poses = forward_kinematics(model, q);
    std::vector<Pose> out;
    out.reserve(body_link.size());
    for (int l : body_link) out.push_back(X_WB * poses[l]);
    return out;
  };
  kinematics.joint_axes = [&](const Eigen::VectorXd& q) {
    const std::vector<Pose> poses = forward_kinematics(model, q);
    std::vector<JointAxis> axes(model.dof());
    for (int k = 0; k < model.dof(); ++k) {
      const Joint& joint = model.joint(model.movable_joints()[k]);
      const Pose X_WJ = X_WB * poses[joint.parent_link] * joint.X_PJ;
      axes[k].point = X_WJ.translation();
      axes[k].direction = X_WJ.linear() * joint.axis;
      axes[k].revolute = joint.type != JointType::kPrismatic;
    }
    return axes;
  };

  SweepOptions sweep_options;
  sweep_options.tolerance = options.tolerance;
  sweep_options.max_depth = options.max_depth;
  sweep_options.inflate = true;
  auto volume = sweep(bodies, kinematics, path, sweep_options);
  if (!volume) {
    return make_error(volume.error().code,
                      fmt::format("check_swept_path: sweep: {}", volume.error().message));
  }
  result.volume = std::move(*volume);
  for (std::size_t b : result.volume.piece_link) result.piece_body.push_back(body_name.at(b));

  const Scene* scene = checker.scene();
  if (scene == nullptr) return result;
  // One set per body, so a hit names the body.
  std::vector<ConvexSet> per_body(bodies.size());
  const auto& pieces = result.volume.set.pieces();
  for (size_t p = 0; p < pieces.size(); ++p) per_body[result.volume.piece_link[p]].add(pieces[p]);
  for (size_t b = 0; b < per_body.size(); ++b) {
    if (per_body[b].empty()) continue;
    const auto names = scene->colliding(per_body[b], checker.scene_exclusions());
    if (!names.empty()) {
      result.collision_free = false;
      result.body = body_name[b];
      result.object = names.front();
      return result;
    }
  }
  return result;
}

Result<SweptCheckResult> check_swept_trajectory(const RobotCollisionChecker& checker,
                                                const Trajectory& trajectory,
                                                const SweptCheckOptions& options) {
  return check_swept_path(checker, trajectory.waypoints(), options);
}

}  // namespace kvp::geometry
