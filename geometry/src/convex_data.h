// Internal: the immutable data behind a ConvexPolyhedron, including its FCL shape.
#pragma once

#include <fcl/geometry/shape/convex.h>

#include <memory>
#include <vector>

#include "geometry/convex.h"

namespace kvp::geometry::detail {

struct ConvexData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> faces;
  std::vector<Plane> planes;
  std::vector<std::array<int, 3>> triangles;
  double volume = 0.0;
  double area = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Aabb box;
  std::shared_ptr<fcl::Convexd> fcl;

  // Builds the derived members and the FCL shape from vertices, CCW faces and their planes.
  static ConvexPolyhedron make(std::vector<Eigen::Vector3d> vertices,
                               std::vector<std::vector<int>> faces, std::vector<Plane> planes);
};

}  // namespace kvp::geometry::detail
