#pragma once
/// @file
/// The nodes of a scene picture (geometry/export.h's export_nodes): tables, objects, robots with
/// their real links, swept volumes. Shared by `kvp-plan --gltf` (swept_export.h) and `kvp-scene`.
///
/// Node names are what a viewer picks by: a scene object keeps its name (object id, "table_<x>"
/// for a support), a robot is "robot:<id>" at its base pose X_WB with one child per link named
/// as the URDF link at X_BL (forward kinematics at the robot's configuration; links without
/// collision geometry are frame-only nodes), a swept volume is "swept r<revision>-s<step>".
/// World frame, metres, z up (geometry/README.md).
///
/// Example:
///   std::vector<geometry::ExportNode> nodes;
///   append_scene(scene, nodes);
///   if (auto ok = append_robot({"robotino1", &model, &geometry, X_WB, q}, nodes); !ok) ...;
///   geometry::export_nodes(nodes, "scene.gltf", geometry::ExportFormat::kGltf);
///
/// Thread safety: pure functions over their arguments.

#include <Eigen/Core>
#include <expected>
#include <string>
#include <vector>

#include "geometry/export.h"
#include "geometry/motion/robot_geometry.h"
#include "geometry/motion/robot_model.h"
#include "geometry/scene.h"
#include "server/core/motion_payload.h"

namespace kvp::server::core {

/// A robot to draw. `model` and `geometry` are not owned and must outlive the call.
struct SceneRobot {
  std::string id;
  const geometry::RobotModel* model = nullptr;
  const geometry::RobotGeometry* geometry = nullptr;
  geometry::Pose X_WB = geometry::Pose::Identity();  ///< base link in the world (m)
  Eigen::VectorXd q;  ///< one entry per movable joint, RobotModel::movable_joints() order
};

/// Every scene object as a world-frame child of the root, named and coloured by its role.
void append_scene(const geometry::Scene& scene, std::vector<geometry::ExportNode>& nodes);

/// "robot:<id>" and one child per link. Errors: a null model or geometry, q of the wrong size
/// or outside the joint limits (naming the joint), a non-finite base pose.
std::expected<void, std::string> append_robot(const SceneRobot& robot,
                                              std::vector<geometry::ExportNode>& nodes);

/// The conservative swept volume (world frame) of a motion's arm trajectory at its base pose
/// `base_goal`, joints it does not name at `q_rest` (e.g. the robot's current configuration).
/// An empty set for a motion of fewer than two arm points (nothing sweeps). Errors, prefixed by
/// `label`: a joint the model does not have, a point of the wrong size or outside the limits.
std::expected<geometry::ConvexSet, std::string> sweep_motion(
    const geometry::RobotModel& model, const geometry::RobotGeometry& geometry,
    const Eigen::VectorXd& q_rest, const MotionPayload& motion, const std::string& label);

/// The name of a plan step's swept volume: "swept r<revision>-s<step>".
std::string swept_name(unsigned revision, unsigned step);

/// A configuration for `model` from joint values by name: joints not named take 0 clamped into
/// their limits. Errors name a joint the model does not have (or that is fixed).
std::expected<Eigen::VectorXd, std::string> configuration_from(
    const geometry::RobotModel& model, const std::vector<std::string>& joint_names,
    const std::vector<double>& joint_positions);

}  // namespace kvp::server::core
