// The robot's collision geometry as the geometry layer's convex sets, one ConvexSet per link.
//
// URDF primitives become convex polyhedra in the link frame L (pieces already moved by the
// collision origin X_LS): a box exactly; a cylinder as a prism over a regular polygon
// circumscribing the circle (so the piece contains the true cylinder: conservative); a sphere as
// a hull of points on a sphere enlarged so the hull contains the true sphere. Meshes go through
// the geometry layer's pipeline (load, weld, simplify, HACD, hulls: decompose_file), through the
// on-disk DecompositionCache when one is given, so a restart does not redo them. Mesh scale
// must be uniform.
//
// Ownership and thread safety: a RobotGeometry refers to its RobotModel (which must outlive it)
// and is immutable after create(); const methods are safe from any number of threads.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/decompose.h"
#include "geometry/error.h"
#include "geometry/motion/robot_model.h"
#include "geometry/pose.h"

namespace kvp::geometry {

struct RobotGeometryOptions {
  std::size_t cylinder_segments = 12;  ///< polygon sides of a cylinder's prism (>= 3)
  std::size_t sphere_vertices = 32;    ///< points of a sphere's hull (>= 4)
  DecompositionParams decomposition;   ///< for collision meshes
  /// Cache of mesh decompositions (not owned; may be null: decompose every time).
  const DecompositionCache* cache = nullptr;
};

class RobotGeometry {
 public:
  static Result<RobotGeometry> create(const RobotModel& model,
                                      const RobotGeometryOptions& options = {});

  const RobotModel& model() const { return *model_; }
  /// Pieces of link `link` in its own frame (pose identity); empty for links without geometry.
  const ConvexSet& link_set(int link) const { return link_sets_.at(link); }
  /// Bounding sphere of a link's pieces in the link frame: centre and radius (m); radius 0 for
  /// links without geometry. Used to skip pairs that cannot touch before exact queries.
  const Eigen::Vector3d& bounding_center(int link) const { return centers_.at(link); }
  double bounding_radius(int link) const { return radii_.at(link); }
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
  std::vector<Eigen::Vector3d> centers_;
  std::vector<double> radii_;
};

/// Convex pieces of one URDF collision shape, in the link frame (one piece for a primitive).
Result<std::vector<ConvexPolyhedron>> shape_pieces(const CollisionShape& shape,
                                                   const std::string& link,
                                                   const RobotGeometryOptions& options = {});

/// Convex piece of one URDF primitive (box, cylinder, sphere), in the link frame.
Result<ConvexPolyhedron> shape_piece(const CollisionShape& shape, const std::string& link,
                                     const RobotGeometryOptions& options = {});

}  // namespace kvp::geometry
