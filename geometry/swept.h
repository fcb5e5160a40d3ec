// Swept volumes of a chain of links along a joint-space path. Forward kinematics comes in as a
// function (this module does not know robot models). Each path segment (consecutive waypoints,
// linear interpolation in joint space) is subdivided adaptively per link until the error bound
// of every sub-segment is within the tolerance; each convex piece of a link then contributes the
// convex hull of its vertices at the two ends of each sub-segment.
//
// Error bound (geometry/README.md, "Swept volumes"): a body point moved by joints with rates
// w_j (revolute) and s_j (prismatic) has |x''| <= sum_k |w_k| (2 W_<k R_k + sum_{j>=k} |w_j| r_j
// + S_>k) + sum_{prismatic k} |s_k| W_<k, where R_k / r_k are the point's distances to a point on /
// the line of axis k, W_<k the summed |w| of the joints before k, S_>k the summed |s| after; the
// chord of a sub-segment is then within |x''|max / 8 of the true path, and so is the hull of the
// piece at the two ends (for one revolute joint this is the design notes' r dtheta^2 / 8).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/pose.h"

namespace kvp::geometry {

// A joint axis in the world frame at some configuration.
struct JointAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // any point on the axis
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit
  bool revolute = true;                                  // false: prismatic along direction
};

struct SweepKinematics {
  // Required: world poses of the links (same order and count as the `links` passed to sweep)
  // at configuration q.
  std::function<std::vector<Pose>(const Eigen::VectorXd& q)> link_poses;
  // Optional, for the analytic bound: world axes of the joints at q, one per entry of q.
  std::function<std::vector<JointAxis>(const Eigen::VectorXd& q)> joint_axes;
  // With joint_axes: for each link, the entries of q that move it, ordered root to tip.
  std::vector<std::vector<int>> link_joints;
};

struct SweepOptions {
  double tolerance = 0.005;  // metres: bound on how far the true sweep may leave the hulls
  // Push each hull out by its bound (plane offset), making the volume conservative.
  bool inflate = false;
  std::size_t max_depth = 12;             // at most 2^max_depth sub-segments per path segment
  std::size_t max_vertices_per_hull = 0;  // reduce each hull to this budget (0: keep all)
};

struct SweptVolume {
  ConvexSet set;                        // world frame, identity pose
  std::vector<std::size_t> piece_link;  // link index of each piece of `set`
  std::vector<double> piece_bound;      // error bound of each piece (m), reduction included
  double max_bound = 0.0;               // largest piece bound
  std::size_t configurations = 0;       // forward-kinematics evaluations
  std::size_t subsegments = 0;          // summed over links
  // True when the bound came from joint axes; false: midpoint estimate (exact for a single
  // revolute joint and for translations, an estimate otherwise).
  bool analytic_bound = false;
  bool inflated = false;
};

// `links[i]` is link i's geometry in its link frame (the set's own pose is its offset in that
// frame, e.g. a URDF collision origin). `path`: joint-space waypoints (>= 1, equal sizes).
// Errors: kInvalidArgument (empty links/path, size mismatches, tolerance <= 0, FK returning the
// wrong number of poses, link_joints indices out of range), kNonFinite, pose errors from FK.
Result<SweptVolume> sweep(const std::vector<ConvexSet>& links, const SweepKinematics& kinematics,
                          const std::vector<Eigen::VectorXd>& path,
                          const SweepOptions& options = {});

// Largest distance (m) from a vertex of any link piece, at `samples_per_segment` evenly spaced
// configurations of every path segment, to the union of the swept pieces: the measured error
// of a sweep against a finely sampled reference (0 when every sampled pose is covered).
Result<double> measure_sweep_error(const SweptVolume& swept, const std::vector<ConvexSet>& links,
                                   const SweepKinematics& kinematics,
                                   const std::vector<Eigen::VectorXd>& path,
                                   std::size_t samples_per_segment);

}  // namespace kvp::geometry
