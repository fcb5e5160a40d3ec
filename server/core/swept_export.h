#pragma once
/// @file
/// The scene and the swept volumes of a plan's motions, written for looking (glTF or OBJ through
/// geometry/export.h): for `kvp-plan --gltf`.
///
/// The picture holds the scene objects with their names and roles (tables "table_<x>", blocks
/// by id), the robot with its real links posed at its world configuration (scene_export.h:
/// "robot:<id>" at X_WB, one child per URDF link at X_BL), and for each motion a conservative
/// swept volume of the robot's links along its arm trajectory at its base pose (geometry's
/// sweep(), hulls inflated by their error bound: every point the arm occupies is inside), role
/// kSwept (translucent), named "swept r<revision>-s<step>" after the plan step that carries it.
/// World frame, metres, z up. Computing the hulls costs ~0.1-0.3 s per long motion.
/// Thread safety: reentrant (reads its arguments only).

#include <expected>
#include <string>
#include <vector>

#include "geometry/scene.h"
#include "knowledge/state.h"
#include "server/core/geometric_oracle.h"
#include "server/core/geometric_world.h"
#include "server/core/motion_payload.h"
#include "server/core/types.h"

namespace kvp::server::core {

/// A motion of a plan step.
struct PlanMotion {
  unsigned revision = 1;
  unsigned step = 0;  ///< the step's id within its revision (Node::step_id)
  MotionPayload motion;
};

/// Where the robot stands in the picture: base pose and joint values by name (joints not named
/// stay at the robot's `park` configuration).
struct RobotPlacement {
  std::string id = "robot";
  Se2 base;
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
};

/// The motions of an exported plan's steps, in node order. Errors name the step whose motion
/// payload does not decode.
std::expected<std::vector<PlanMotion>, std::string> plan_motions(const std::vector<Node>& nodes,
                                                                 unsigned revision);

/// Joints a motion does not name stay at the robot's `park` configuration. Errors (naming the
/// element): an unknown joint name, a point of the wrong size or outside the joint limits, an
/// output path with an unknown extension (.glb, .gltf, .obj), a write failure.
std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const geometry::Scene& scene,
                                                    const std::vector<PlanMotion>& motions,
                                                    const RobotPlacement& placement,
                                                    const std::string& path);

/// With the scene of the stacking world in knowledge state `s` (tables and placed blocks),
/// e.g. the plan's initial state.
std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const StackingWorld& world,
                                                    const knowledge::KnowledgeState& s,
                                                    const std::vector<PlanMotion>& motions,
                                                    const RobotPlacement& placement,
                                                    const std::string& path);

}  // namespace kvp::server::core
