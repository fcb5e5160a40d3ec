// Pairwise queries through FCL 0.7 with GST_LIBCCD (collision: libccd MPR; distance: libccd GJK;
// penetration: libccd MPR penetration). All positions are world-frame metres.
// Thread safety: every function here is safe to call concurrently on shared inputs.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>

#include "geometry/convex.h"
#include "geometry/convex_set.h"

namespace kvp::geometry {

struct DistanceInfo {
  // >= 0; 0 when the two touch or overlap. +inf when either side is empty.
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // nearest point on a (world)
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // nearest point on b (world)
  std::size_t piece_a = 0, piece_b = 0;               // which pieces are nearest
  // A certified lower bound on the true distance (the gap between the two shapes along the
  // direction point_a -> point_b). libccd's GJK can stop early on near-parallel faces and
  // over-estimate the distance (geometry/README.md); distance - lower_bound bounds that error.
  // Set by distance_info and the set-level distance; equal to distance when it is 0.
  double lower_bound = 0.0;
};

struct PenetrationInfo {
  double depth = 0.0;                                  // >= 0, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, moving b by depth*normal separates
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // a contact point (world)
  std::size_t piece_a = 0, piece_b = 0;
};

// Pieces at poses (pa, pb map each piece's frame to the world).
bool collide(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b, const Pose& pb);
// Distance only (no nearest points); 0 when colliding.
double distance(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b,
                const Pose& pb);
DistanceInfo distance_info(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b,
                           const Pose& pb);
// Empty when the pieces do not overlap.
std::optional<PenetrationInfo> penetration(const ConvexPolyhedron& a, const Pose& pa,
                                           const ConvexPolyhedron& b, const Pose& pb);

// Sets at their own poses (pieces pairs are culled by world AABBs first).
bool collide(const ConvexSet& a, const ConvexSet& b);
DistanceInfo distance(const ConvexSet& a, const ConvexSet& b);
// Deepest piece-pair penetration; empty when the sets do not overlap.
std::optional<PenetrationInfo> penetration(const ConvexSet& a, const ConvexSet& b);

// Inclusion: every vertex of every piece of `set` satisfies every face plane of `volume`
// (placed at volume_pose) within `tolerance` metres. Exact for convex volumes.
bool inside(const ConvexSet& set, const ConvexPolyhedron& volume,
            const Pose& volume_pose = Pose::Identity(), double tolerance = 1e-9);
// Inclusion in a set of volumes (their union): true when every piece of `set` is inside at least
// one piece of `volumes`. Sufficient, not necessary: a piece straddling two volumes that together
// cover it gives false.
bool inside(const ConvexSet& set, const ConvexSet& volumes, double tolerance = 1e-9);

}  // namespace kvp::geometry
