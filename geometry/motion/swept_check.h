// Conservative swept-volume check of a joint-space path or trajectory against the scene.
//
// Each moving link's convex pieces (and each held object) are swept along the straight
// joint-space segments between waypoints by the geometry layer's sweep(): hulls of consecutive
// poses, subdivided until the analytic error bound is within the tolerance, then inflated by
// that bound, so every point the body occupies during the motion is inside the swept volume.
// A motion that is collision-free at every sampled pose but passes through a thin obstacle
// between samples is rejected. The swept volumes are checked against the scene (with the
// checker's exclusions) at the checker's base pose; self-collision is not checked here (swept
// volumes of two links overlap even when the links never meet at the same time; the planner
// checks self-collision per configuration).
//
// A cheaper exact test runs first (`certify`): each moving body's distance to the scene at the
// segment ends bounds how far it may move before it can touch anything; a configuration-
// independent bound on how far any point of the body moves per unit of each joint (its reach
// from the joint's axis along the chain, plus the body's bounding sphere) bounds how far it does
// move. A segment over which the movement bound is below the sum of the two end clearances is
// free (Schwarzer, Saha and Latombe's test, IEEE T-RO 2005); otherwise it is bisected. Only a
// body that gets closer than `min_clearance` or needs more than `max_certify_depth` halvings
// falls back to the swept hulls. Both are conservative; the first is only quicker when the
// motion keeps some clearance, which the planner's motions usually do.
//
// Trajectories from time_parameterize move along the same straight segments, so checking
// their waypoints checks the trajectory.
//
// Thread safety: reentrant; reads the checker, its geometry and scene only.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/trajectory.h"
#include "geometry/swept.h"

namespace kvp::geometry {

struct SweptCheckOptions {
  double tolerance = 0.005;    ///< m: bound on the sweep's approximation error (then inflated)
  std::size_t max_depth = 12;  ///< at most 2^max_depth sub-segments per path segment
  /// Try the clearance certificate first; when it proves the motion free, no volume is built
  /// (set false to always get `volume`, e.g. for export).
  bool certify = true;
  double min_clearance = 0.001;        ///< m: closer than this, use the swept hulls
  std::size_t max_certify_depth = 10;  ///< bisections per path segment and body
};

struct SweptCheckResult {
  bool collision_free = true;
  std::string body;    ///< first colliding link or held object
  std::string object;  ///< the scene object it sweeps through
  /// True when the clearance certificate proved the motion free (then `volume` is empty).
  bool certified = false;
  std::size_t distance_queries = 0;  ///< body-to-scene distances of the certificate
  /// The conservative swept volume (world frame), e.g. for export; empty when certified.
  SweptVolume volume;
  /// Names of the body each piece of volume.set belongs to.
  std::vector<std::string> piece_body;
};

/// Errors: path empty, waypoints of the wrong size or outside the limits, errors of sweep().
/// A path with one waypoint sweeps nothing and is collision-free here (the configuration
/// itself is the checker's business).
Result<SweptCheckResult> check_swept_path(const RobotCollisionChecker& checker,
                                          const std::vector<Eigen::VectorXd>& path,
                                          const SweptCheckOptions& options = {});

/// check_swept_path on the trajectory's waypoints.
Result<SweptCheckResult> check_swept_trajectory(const RobotCollisionChecker& checker,
                                                const Trajectory& trajectory,
                                                const SweptCheckOptions& options = {});

}  // namespace kvp::geometry
