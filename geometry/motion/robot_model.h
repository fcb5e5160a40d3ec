// A robot's kinematic tree: links, joints, limits, collision shapes and named chains.
//
// Frames and naming: every link L has a frame; the root link's frame is the robot base frame B.
// X_AB is the pose of frame B in frame A (p_A = X_AB * p_B). A joint J between parent link P and
// child link C has its frame at X_PJ (fixed, from the URDF origin); at position q the child is
// X_PC = X_PJ * motion(axis, q). For a mobile robot the base pose in the world, X_WB, is an SE(2)
// pose given by the caller, not a joint of the model.
// Units: SI throughout (m, rad, s; revolute limits in rad, rad/s, rad/s^2; prismatic in m, m/s,
// m/s^2).
// Configurations: a vector q over the model's movable joints in `movable_joints()` order; fixed
// joints have no entry.
//
// Example:
//   auto model = kvp::geometry::load_robot_model("deploy/models/katana_robotino.urdf");
//   if (!model) { log(model.error().message); return; }
//   Eigen::VectorXd q = model->home_configuration();
//   if (auto ok = model->check_configuration(q); !ok) log(ok.error().message);
//
// Thread safety: a RobotModel is immutable after construction; const methods may be called
// from any number of threads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/error.h"
#include "geometry/pose.h"

namespace kvp::geometry {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// Limits of one movable joint. Position limits of a continuous joint are -inf/+inf.
struct JointLimits {
  double lower = 0.0;             ///< rad or m
  double upper = 0.0;             ///< rad or m, >= lower
  double max_velocity = 0.0;      ///< rad/s or m/s, > 0
  double max_acceleration = 0.0;  ///< rad/s^2 or m/s^2, > 0 when known
  bool has_acceleration = false;  ///< false when neither the URDF nor its sidecar gives one
};

/// One collision shape of a link, in the link frame L (X_LS: pose of the shape frame S in L).
/// Box: `size` holds the full edge lengths; cylinder: (radius, radius, length) along S's z;
/// sphere: (radius, radius, radius); mesh: `mesh_path` (absolute) scaled by `size`.
struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  std::string name;  ///< the URDF collision name, or "<link>/<index>" when unnamed
  Pose X_LS = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::filesystem::path mesh_path;
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into joints(), -1 for the root
  std::vector<int> child_joints;
  std::vector<CollisionShape> collision;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Pose X_PJ = Pose::Identity();                     ///< joint frame in the parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit vector in the joint frame
  JointLimits limits;                               ///< meaningful for movable joints only
  int q_index = -1;                                 ///< entry in a configuration, -1 if fixed
};

/// A named chain from a base link to a tip link (the tip frame is what IK places).
struct ChainSpec {
  std::string name;
  std::string base_link;
  std::string tip_link;
};

/// Everything a RobotModel is built from; RobotModel::create validates it.
struct RobotModelData {
  std::string name;
  std::vector<Link> links;  ///< parent_joint/child_joints are filled by create()
  std::vector<Joint> joints;
  std::vector<ChainSpec> chains;
  std::vector<std::pair<std::string, std::string>> disabled_collisions;
  std::string mobile_base_link;  ///< empty for a fixed robot
};

class RobotModel {
 public:
  /// Validates names (unique, every joint's links exist), the tree (one root, no cycles),
  /// limits (finite, lower <= upper, velocity > 0, acceleration > 0 when given) and chain and
  /// collision-pair names. Errors name the offending element.
  static Result<RobotModel> create(RobotModelData data);

  const std::string& name() const { return name_; }
  std::span<const Link> links() const { return links_; }
  std::span<const Joint> joints() const { return joints_; }
  const Link& link(int index) const { return links_.at(index); }
  const Joint& joint(int index) const { return joints_.at(index); }
  int root_link() const { return root_link_; }

  /// Number of movable joints, the size of a configuration.
  int dof() const { return static_cast<int>(movable_joints_.size()); }
  /// Joint indices of the configuration entries, in order.
  std::span<const int> movable_joints() const { return movable_joints_; }
  /// Joint indices with every parent link's joint before its children (for forward kinematics).
  std::span<const int> joints_in_tree_order() const { return tree_order_; }

  std::optional<int> find_link(std::string_view name) const;
  std::optional<int> find_joint(std::string_view name) const;
  /// Like find_link/find_joint, with an error naming the missing element.
  Result<int> link_index(std::string_view name) const;
  Result<int> joint_index(std::string_view name) const;

  std::span<const ChainSpec> chains() const { return chains_; }
  const ChainSpec* find_chain(std::string_view name) const;
  /// Link whose pose X_WB is the SE(2) base pose; empty for a fixed robot.
  const std::string& mobile_base_link() const { return mobile_base_link_; }

  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  Eigen::VectorXd max_velocities() const;
  /// +inf for joints without an acceleration limit.
  Eigen::VectorXd max_accelerations() const;
  /// Zero clamped into the limits: a configuration that is always within them.
  Eigen::VectorXd home_configuration() const;

  /// Checks size, finiteness and position limits (with `tolerance`, rad or m); the error names
  /// the first offending joint and its limits.
  Result<void> check_configuration(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  /// Whether the pair (a, b) of link indices is checked for self-collision: false for a == b,
  /// for links joined by one joint (adjacent), for links rigidly connected through fixed joints
  /// only, and for pairs disabled by the model.
  bool self_collision_enabled(int a, int b) const;

 private:
  RobotModel() = default;

  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<ChainSpec> chains_;
  std::string mobile_base_link_;
  int root_link_ = 0;
  std::vector<int> movable_joints_;
  std::vector<int> tree_order_;
  std::map<std::string, int, std::less<>> link_by_name_;
  std::map<std::string, int, std::less<>> joint_by_name_;
  std::vector<char> collision_enabled_;  // links x links, row-major
};

/// "revolute", "continuous", ...
std::string_view to_string(JointType type);

}  // namespace kvp::geometry
