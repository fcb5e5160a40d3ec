#pragma once
/// @file
/// The scene and the swept volumes of a plan's motions, written for looking (glTF or OBJ through
/// geometry/export.h): for `kvp-plan --gltf`.
///
/// Each motion (a decoded plan payload, motion_payload.h) becomes a conservative swept volume of
/// the robot's moving links along its arm trajectory at its base pose (geometry's sweep(), hulls
/// inflated by their error bound: every point the arm occupies is inside), role kSwept, named
/// "motion<i>_swept", plus the robot at the motion's final configuration, role kRobot, named
/// "motion<i>_<link>". Scene objects keep their names and roles. World frame, metres, z up.
/// Computing the hulls costs ~0.1-0.3 s per long motion: meant for a plan's few motions.
/// Thread safety: reentrant (reads its arguments only).

#include <expected>
#include <string>
#include <vector>

#include "geometry/scene.h"
#include "knowledge/state.h"
#include "server/core/geometric_oracle.h"
#include "server/core/geometric_world.h"
#include "server/core/motion_payload.h"

namespace kvp::server::core {

/// Joints the motions do not name stay at the robot's `park` configuration. Errors (naming the
/// element): an unknown joint name, a point of the wrong size or outside the joint limits, an
/// output path with an unknown extension (.glb, .gltf, .obj), a write failure.
std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const geometry::Scene& scene,
                                                    const std::vector<MotionPayload>& motions,
                                                    const std::string& path);

/// With the scene of the stacking world in knowledge state `s` (tables and placed blocks),
/// e.g. the plan's initial state.
std::expected<void, std::string> write_plan_volumes(const GeometricRobot& robot,
                                                    const StackingWorld& world,
                                                    const knowledge::KnowledgeState& s,
                                                    const std::vector<MotionPayload>& motions,
                                                    const std::string& path);

}  // namespace kvp::server::core
