// Viewing cones: a camera frustum as a convex polyhedron, and visibility of a set: inside the cone
// and not occluded by the other sets of a scene.
//
// Camera frame (as ROS optical frames): +z along the optical axis, +x right, +y down; the camera
// pose maps it to the world. Units: metres, radians.
//
// Occlusion test (geometry/README.md, "Viewing cones"): lines of sight from the camera origin to
// sample points of the target (every vertex and every face centroid of its pieces, moved
// surface_margin toward the piece's centroid), each a thin square prism of half-width ray_radius
// that stops surface_margin short of the sample, tested against the scene through the broad
// phase. The target never occludes itself.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/convex.h"
#include "geometry/convex_set.h"
#include "geometry/scene.h"

namespace kvp::geometry {

struct CameraModel {
  double fov_y = 1.0;          // vertical field of view, radians, in (0, pi)
  double aspect = 4.0 / 3.0;   // width / height, > 0
  double near_distance = 0.1;  // > 0
  double far_distance = 5.0;   // > near
};

// The frustum in the camera frame (8 vertices, 6 planes). Errors: kInvalidArgument, kNonFinite.
Result<ConvexPolyhedron> make_frustum(const CameraModel& camera);
// The frustum as a set placed at the camera pose (for scenes, inclusion queries and export).
Result<ConvexSet> make_view_cone(const CameraModel& camera, const Pose& camera_pose);

struct VisibilityOptions {
  // Visible needs at least this fraction of unoccluded samples (1: all of them).
  double min_visible_fraction = 1.0;
  double ray_radius = 0.001;      // m: half-width of each line of sight
  double surface_margin = 0.005;  // m: lines of sight stop this short of the target
  Exclusions exclude;             // scene objects that never occlude (e.g. the robot's own hand)
};

struct VisibilityResult {
  bool visible = false;      // inside_cone && visible_fraction >= min_visible_fraction
  bool inside_cone = false;  // every vertex of the target inside the frustum
  double visible_fraction = 0.0;
  std::size_t samples = 0;
  std::size_t visible_samples = 0;
  std::vector<std::string> occluders;  // sorted names of the objects blocking any line of sight
};

// A target in the scene (excluded from occluders). kNotFound, camera errors.
Result<VisibilityResult> visibility(const Scene& scene, std::string_view target,
                                    const CameraModel& camera, const Pose& camera_pose,
                                    const VisibilityOptions& options = {});
// A target given as a set (at its own pose); every scene object not excluded may occlude.
Result<VisibilityResult> visibility(const Scene& scene, const ConvexSet& target,
                                    const CameraModel& camera, const Pose& camera_pose,
                                    const VisibilityOptions& options = {});

}  // namespace kvp::geometry
