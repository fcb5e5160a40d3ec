// The robot's collision geometry as the geometry layer's convex sets, one ConvexSet per link.
//
// URDF primitives become convex polyhedra in the link frame L (pieces already moved by the
// collision origin X_LS): a box exactly; a cylinder as a prism over a regular polygon
// circumscribing the circle (so the piece contains the true cylinder: conservative); a sphere as
// a hull of points on a sphere enlarged so the hull contains the true sphere. Meshes go through
// the geometry layer's mesh pipeline (not available yet in kvp_geometry: a mesh gives
// kInvalidArgument naming the link and file).
//
// Ownership and thread safety: a RobotGeometry refers to its RobotModel (which must outlive it)
// and is immutable after create(); const methods are safe from any number of threads.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/error.h"
#include "geometry/motion/robot_model.h"
#include "geometry/pose.h"

namespace kvp::geometry {

struct RobotGeometryOptions {
  std::size_t cylinder_segments = 12;  ///< polygon sides of a cylinder's prism (>= 3)
  std::size_t sphere_vertices = 32;    ///< points of a sphere's hull (>= 4)
};

class RobotGeometry {
 public:
  static Result<RobotGeometry> create(const RobotModel& model,
                                      const RobotGeometryOptions& options = {});

  const RobotModel& model() const { return *model_; }
  /// Pieces of link `link` in its own frame (pose identity); empty for links without geometry.
  const ConvexSet& link_set(int link) const { return link_sets_.at(link); }
  /// Links that have at least one piece, in link order.
  const std::vector<int>& links_with_geometry() const { return links_with_geometry_; }
  /// Every link's set placed in the world at base pose X_WB and configuration q (indexed by
  /// link; links without geometry give empty sets). `placed` is resized.
  /// Precondition: q.size() == model().dof() (throws std::invalid_argument).
  void place(const Pose& X_WB, const Eigen::VectorXd& q, std::vector<ConvexSet>& placed) const;

 private:
  RobotGeometry() = default;
  const RobotModel* model_ = nullptr;
  std::vector<ConvexSet> link_sets_;
  std::vector<int> links_with_geometry_;
};

/// Convex piece of one URDF collision shape, in the link frame.
Result<ConvexPolyhedron> shape_piece(const CollisionShape& shape, const std::string& link,
                                     const RobotGeometryOptions& options = {});

}  // namespace kvp::geometry
