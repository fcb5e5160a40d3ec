#include "geometry/motion/robot_collision.h"

#include <fmt/format.h>

#include <algorithm>

#include "geometry/motion/kinematics.h"
#include "geometry/queries.h"

namespace kvp::geometry {

RobotCollisionChecker::RobotCollisionChecker(const RobotGeometry& geometry, const Scene* scene,
                                             const Pose& X_WB)
    : geometry_(&geometry), scene_(scene), X_WB_(X_WB) {
  const RobotModel& model = geometry.model();
  const auto& links = geometry.links_with_geometry();
  for (size_t i = 0; i < links.size(); ++i) {
    for (size_t j = i + 1; j < links.size(); ++j) {
      if (model.self_collision_enabled(links[i], links[j])) {
        self_pairs_.emplace_back(links[i], links[j]);
      }
    }
  }
}

Result<void> RobotCollisionChecker::attach(AttachedObject object) {
  const RobotModel& model = geometry_->model();
  Attached attached;
  auto link = model.link_index(object.link);
  if (!link) {
    return make_error(ErrorCode::kNotFound,
                      fmt::format("attach '{}': {}", object.name, link.error().message));
  }
  attached.link = *link;
  attached.skipped_links.push_back(*link);
  for (const std::string& name : object.allowed_links) {
    auto allowed = model.link_index(name);
    if (!allowed) {
      return make_error(ErrorCode::kNotFound,
                        fmt::format("attach '{}': {}", object.name, allowed.error().message));
    }
    attached.skipped_links.push_back(*allowed);
  }
  if (object.set.empty()) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("attach '{}': the object has no pieces", object.name));
  }
  attached.object = std::move(object);
  attached_.push_back(std::move(attached));
  return {};
}

std::vector<std::pair<const AttachedObject*, int>> RobotCollisionChecker::attached() const {
  std::vector<std::pair<const AttachedObject*, int>> out;
  for (const Attached& a : attached_) out.emplace_back(&a.object, a.link);
  return out;
}

bool RobotCollisionChecker::is_valid(const Eigen::VectorXd& q) const {
  return !check(X_WB_, q).in_collision;
}

bool RobotCollisionChecker::is_valid_at(const Pose& X_WB, const Eigen::VectorXd& q) const {
  return !check(X_WB, q).in_collision;
}

CollisionReport RobotCollisionChecker::check(const Pose& X_WB, const Eigen::VectorXd& q) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  const RobotModel& model = geometry_->model();
  thread_local std::vector<ConvexSet> placed;
  geometry_->place(X_WB, q, placed);

  CollisionReport report;
  auto hit = [&](std::string first, std::string second) {
    report.in_collision = true;
    report.first = std::move(first);
    report.second = std::move(second);
    return report;
  };

  // Held objects, placed by their link's pose.
  thread_local std::vector<ConvexSet> held;
  held.resize(attached_.size());
  for (size_t i = 0; i < attached_.size(); ++i) {
    const Attached& a = attached_[i];
    // The link's world pose: from the placed set if it has geometry, else from kinematics.
    Pose X_WL = placed[a.link].empty() ? X_WB * forward_kinematics(model, q)[a.link]
                                       : placed[a.link].pose();
    held[i] = a.object.set;
    if (!held[i].set_pose(X_WL * a.object.set.pose())) {
      return hit(a.object.name, "(invalid pose)");
    }
  }

  if (scene_ != nullptr) {
    for (int l : geometry_->links_with_geometry()) {
      if (scene_->collides(placed[l], exclusions_)) {
        const auto names = scene_->colliding(placed[l], exclusions_);
        return hit(model.link(l).name, names.empty() ? std::string() : names.front());
      }
    }
    for (size_t i = 0; i < attached_.size(); ++i) {
      if (scene_->collides(held[i], exclusions_)) {
        const auto names = scene_->colliding(held[i], exclusions_);
        return hit(attached_[i].object.name, names.empty() ? std::string() : names.front());
      }
    }
  }
  if (check_self_) {
    for (const auto& [a, b] : self_pairs_) {
      // Bounding spheres first: most pairs are far apart and the exact query costs ~0.5 us.
      const Eigen::Vector3d ca = placed[a].pose() * geometry_->bounding_center(a);
      const Eigen::Vector3d cb = placed[b].pose() * geometry_->bounding_center(b);
      const double reach = geometry_->bounding_radius(a) + geometry_->bounding_radius(b);
      if ((ca - cb).squaredNorm() > reach * reach) continue;
      if (collide(placed[a], placed[b])) return hit(model.link(a).name, model.link(b).name);
    }
    for (size_t i = 0; i < attached_.size(); ++i) {
      const Attached& a = attached_[i];
      for (int l : geometry_->links_with_geometry()) {
        if (std::find(a.skipped_links.begin(), a.skipped_links.end(), l) != a.skipped_links.end()) {
          continue;
        }
        if (collide(held[i], placed[l])) return hit(a.object.name, model.link(l).name);
      }
      for (size_t j = i + 1; j < attached_.size(); ++j) {
        if (collide(held[i], held[j])) return hit(a.object.name, attached_[j].object.name);
      }
    }
  }
  return report;
}

}  // namespace kvp::geometry
