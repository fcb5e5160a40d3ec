// Collision checking of robot configurations: the robot's link sets against a Scene and against
// themselves, with objects held in the gripper moving with their link.
//
// Self-collision skips the pairs RobotModel::self_collision_enabled rules out (same rigid body,
// adjacent through one joint, disabled by the model). A held object is checked against the scene
// and against every robot link except the link it is attached to and its `allowed_links` (the
// fingers that hold it).
//
// Example:
//   auto geometry = RobotGeometry::create(model);
//   RobotCollisionChecker checker(*geometry, &scene, X_WB);
//   checker.attach({"cup", "katana_gripper_tool_frame", cup_set_with_pose_X_LO,
//                   {"katana_r_finger_link", "katana_l_finger_link"}});
//   bool ok = checker.is_valid(q);
//
// Ownership: the checker refers to the RobotGeometry and the Scene (not owned; both must outlive
// it and the scene must not change while the checker is used).
// Thread safety: is_valid, is_valid_at and check may run concurrently (the scene's const queries
// are concurrent-safe; the check counter is atomic). attach, detach_all, set_base_pose and
// set_scene_exclusions must not overlap any other call.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/motion/configuration_validity.h"
#include "geometry/motion/robot_geometry.h"
#include "geometry/pose.h"
#include "geometry/scene.h"

namespace kvp::geometry {

/// An object rigidly attached to a robot link (held in the gripper).
struct AttachedObject {
  std::string name;
  std::string link;  ///< the link it moves with (e.g. the tool frame)
  /// Pieces in the object's frame O; set.pose() is X_LO, the object's pose in the link frame.
  ConvexSet set;
  /// Robot links allowed to touch it (the fingers and palm holding it).
  std::vector<std::string> allowed_links;
};

/// The first contact found, for diagnostics.
struct CollisionReport {
  bool in_collision = false;
  std::string first;   ///< a robot link or attached object
  std::string second;  ///< a scene object, robot link or attached object
};

class RobotCollisionChecker final : public ConfigurationValidity {
 public:
  /// `scene` may be null (self-collision only).
  RobotCollisionChecker(const RobotGeometry& geometry, const Scene* scene,
                        const Pose& X_WB = Pose::Identity());

  /// Errors: unknown link or allowed link (kNotFound), a set without pieces (kInvalidArgument).
  Result<void> attach(AttachedObject object);
  void detach_all() { attached_.clear(); }
  const Pose& base_pose() const { return X_WB_; }
  void set_base_pose(const Pose& X_WB) { X_WB_ = X_WB; }
  /// Scene objects never checked (e.g. the held object's own entry, the surface under it).
  void set_scene_exclusions(Exclusions exclusions) { exclusions_ = std::move(exclusions); }
  /// Enables or disables the robot-against-itself checks (on by default).
  void set_check_self(bool check) { check_self_ = check; }

  /// At the checker's base pose. Precondition: q.size() == model dof.
  bool is_valid(const Eigen::VectorXd& q) const override;
  bool is_valid_at(const Pose& X_WB, const Eigen::VectorXd& q) const;
  CollisionReport check(const Pose& X_WB, const Eigen::VectorXd& q) const;

  /// Configurations checked since construction or the last reset (all threads).
  std::uint64_t check_count() const { return checks_.load(std::memory_order_relaxed); }
  void reset_check_count() { checks_.store(0, std::memory_order_relaxed); }

  const RobotGeometry& geometry() const { return *geometry_; }
  const Scene* scene() const { return scene_; }
  const Exclusions& scene_exclusions() const { return exclusions_; }
  /// Attached objects with the link index each moves with.
  std::vector<std::pair<const AttachedObject*, int>> attached() const;

 private:
  struct Attached {
    AttachedObject object;
    int link = -1;
    std::vector<int> skipped_links;
  };

  const RobotGeometry* geometry_;
  const Scene* scene_;
  Pose X_WB_;
  Exclusions exclusions_;
  bool check_self_ = true;
  std::vector<Attached> attached_;
  std::vector<std::pair<int, int>> self_pairs_;
  mutable std::atomic<std::uint64_t> checks_{0};
};

}  // namespace kvp::geometry
