// Internal: one call into reentrant qhull (libqhull_r), safe from any thread.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "geometry/convex.h"

namespace kvp::geometry::detail {

struct HullFacet {
  Eigen::Vector3d normal;     // unit, outward
  double offset;              // normal . x <= offset inside
  std::vector<int> vertices;  // indices into the input points, unordered
};

struct RawHull {
  std::vector<int> vertex_ids;  // input indices of the hull vertices
  std::vector<HullFacet> facets;
};

// Errors: kDegenerate (flat/singular input), kInternal (other qhull failures).
Result<RawHull> qhull3(std::span<const Eigen::Vector3d> points);

}  // namespace kvp::geometry::detail
