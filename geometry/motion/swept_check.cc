#include "geometry/motion/swept_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "geometry/motion/kinematics.h"

namespace kvp::geometry {
namespace {

// Bounding sphere (centre, radius) of a set's vertices in the frame its pose maps to.
std::pair<Eigen::Vector3d, double> bounding_sphere(const ConvexSet& set) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& piece : set.pieces()) {
    for (const auto& v : piece.vertices()) {
      const Eigen::Vector3d p = set.pose() * v;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3d c = (lo + hi) / 2;
  double r = 0;
  for (const auto& piece : set.pieces()) {
    for (const auto& v : piece.vertices()) r = std::max(r, (set.pose() * v - c).norm());
  }
  return {c, r};
}

// For a body on `link` (bounding sphere centre c in the link frame, radius r): for each entry k
// of `entries` (root to tip), an upper bound on |dp/dq_k| over all configurations for every
// point p of the body: for a revolute joint its distance from the joint's origin (on the axis),
// at most the summed offsets of the joints after k down to the link (prismatic ones at their
// largest extension) plus |c| + r; for a prismatic joint 1.
std::vector<double> reach_bounds(const RobotModel& model, int link, const std::vector<int>& entries,
                                 const Eigen::Vector3d& c, double r) {
  // Joints from the link up to the root, tip first.
  std::vector<int> joints;
  for (int j = model.link(link).parent_joint; j >= 0;
       j = model.link(model.joint(j).parent_link).parent_joint) {
    joints.push_back(j);
  }
  std::vector<double> out;
  for (int k : entries) {
    double reach = c.norm() + r;
    bool prismatic = false;
    for (int j : joints) {
      const Joint& joint = model.joint(j);
      if (joint.q_index == k) {
        prismatic = joint.type == JointType::kPrismatic;
        break;
      }
      // Joint j lies after k: its origin offset, and its own travel when it slides.
      reach += joint.X_PJ.translation().norm();
      if (joint.type == JointType::kPrismatic) {
        reach += std::max(std::abs(joint.limits.lower), std::abs(joint.limits.upper));
      }
    }
    out.push_back(prismatic ? 1.0 : reach);
  }
  return out;
}

// True when the clearance test proves every body's motion along the path free of the scene.
bool certify_clearance(const RobotCollisionChecker& checker, const std::vector<ConvexSet>& bodies,
                       const std::vector<int>& body_link,
                       const std::vector<std::vector<int>>& body_entries,
                       const std::vector<Eigen::VectorXd>& path, const SweptCheckOptions& options,
                       std::size_t& queries) {
  const RobotModel& model = checker.geometry().model();
  const Scene& scene = *checker.scene();
  const Pose X_WB = checker.base_pose();
  std::vector<Pose> poses;
  for (size_t b = 0; b < bodies.size(); ++b) {
    const auto [c, r] = bounding_sphere(bodies[b]);
    const std::vector<double> reach = reach_bounds(model, body_link[b], body_entries[b], c, r);
    auto movement = [&](const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) {
      double m = 0;
      for (size_t i = 0; i < reach.size(); ++i) {
        m += std::abs(qb[body_entries[b][i]] - qa[body_entries[b][i]]) * reach[i];
      }
      return m;
    };
    // Clearance of the body at q; distances beyond `cap` are not needed (and not computed).
    auto clearance = [&](const Eigen::VectorXd& q, double cap) {
      forward_kinematics(model, q, poses);
      ++queries;
      auto placed = bodies[b].with_pose(X_WB * poses[body_link[b]] * bodies[b].pose());
      if (!placed) return 0.0;
      const double d = scene.distance(*placed, checker.scene_exclusions(), cap).distance;
      return std::isfinite(d) ? d : cap;
    };
    const std::function<bool(const Eigen::VectorXd&, const Eigen::VectorXd&, double, double,
                             std::size_t)>
        free = [&](const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double da, double db,
                   std::size_t depth) {
          const double m = movement(qa, qb);
          if (m < da + db) return true;
          if (depth >= options.max_certify_depth) return false;
          const Eigen::VectorXd mid = (qa + qb) / 2;
          const double dm = clearance(mid, m + 2 * options.min_clearance);
          if (dm < options.min_clearance) return false;
          return free(qa, mid, da, dm, depth + 1) && free(mid, qb, dm, db, depth + 1);
        };
    // Distances are needed up to the movement bound only (a body that barely moves, e.g. by
    // round-off, still needs min_clearance).
    double total = 2 * options.min_clearance;
    for (size_t i = 0; i + 1 < path.size(); ++i) total += movement(path[i], path[i + 1]);
    double d_prev = clearance(path[0], total);
    if (d_prev < options.min_clearance) return false;
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const double d_next = clearance(path[i + 1], total);
      if (d_next < options.min_clearance) return false;
      if (!free(path[i], path[i + 1], d_prev, d_next, 0)) return false;
      d_prev = d_next;
    }
  }
  return true;
}

}  // namespace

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
  if (options.certify && checker.scene() != nullptr &&
      certify_clearance(checker, bodies, body_link, kinematics.link_joints, path, options,
                        result.distance_queries)) {
    result.certified = true;
    return result;
  }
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
