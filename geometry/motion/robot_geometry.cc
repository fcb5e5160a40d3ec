#include "geometry/motion/robot_geometry.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "geometry/motion/kinematics.h"
#include "geometry/shapes.h"

namespace kvp::geometry {

Result<ConvexPolyhedron> shape_piece(const CollisionShape& shape, const std::string& link,
                                     const RobotGeometryOptions& options) {
  Result<ConvexPolyhedron> piece = make_error(ErrorCode::kInternal, "unset");
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      piece = make_box(shape.size / 2.0);
      break;
    case CollisionShape::Kind::kCylinder: {
      // make_cylinder inscribes its polygon; enlarge the radius so the prism circumscribes.
      const double n = static_cast<double>(std::max<std::size_t>(options.cylinder_segments, 3));
      piece = make_cylinder(shape.size.x() / std::cos(std::numbers::pi / n), shape.size.z() / 2.0,
                            static_cast<std::size_t>(n));
      break;
    }
    case CollisionShape::Kind::kSphere: {
      // A hull of points on a sphere of radius R contains the ball of radius R * cos(theta),
      // theta the largest angle from a facet's centre to its vertices; for >= 32 well-spread
      // points theta < 0.45 rad, so R = r / cos(0.45) covers the true sphere.
      piece = make_sphere_hull(shape.size.x() / std::cos(0.45),
                               std::max<std::size_t>(options.sphere_vertices, 32));
      break;
    }
    case CollisionShape::Kind::kMesh:
      return make_error(
          ErrorCode::kInvalidArgument,
          fmt::format("link '{}': collision '{}' is a mesh; use shape_pieces", link, shape.name));
  }
  if (!piece) {
    return make_error(piece.error().code, fmt::format("link '{}': collision '{}': {}", link,
                                                      shape.name, piece.error().message));
  }
  auto moved = piece->transformed(shape.X_LS);
  if (!moved) {
    return make_error(moved.error().code, fmt::format("link '{}': collision '{}' origin: {}", link,
                                                      shape.name, moved.error().message));
  }
  return moved;
}

Result<std::vector<ConvexPolyhedron>> shape_pieces(const CollisionShape& shape,
                                                   const std::string& link,
                                                   const RobotGeometryOptions& options) {
  if (shape.kind != CollisionShape::Kind::kMesh) {
    auto piece = shape_piece(shape, link, options);
    if (!piece) return std::unexpected(piece.error());
    return std::vector<ConvexPolyhedron>{std::move(*piece)};
  }
  if (std::abs(shape.size.x() - shape.size.y()) > 1e-12 ||
      std::abs(shape.size.x() - shape.size.z()) > 1e-12) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("link '{}': mesh '{}' has a non-uniform scale", link,
                                  shape.mesh_path.string()));
  }
  MeshLoadOptions load;
  load.scale = shape.size.x();
  auto decomposition =
      decompose_file(shape.mesh_path.string(), options.decomposition, load, options.cache);
  if (!decomposition) {
    return make_error(decomposition.error().code,
                      fmt::format("link '{}': mesh '{}': {}", link, shape.mesh_path.string(),
                                  decomposition.error().message));
  }
  std::vector<ConvexPolyhedron> pieces;
  for (const ConvexPolyhedron& piece : decomposition->set.pieces()) {
    auto moved = piece.transformed(shape.X_LS);
    if (!moved) return std::unexpected(moved.error());
    pieces.push_back(std::move(*moved));
  }
  return pieces;
}

Result<RobotGeometry> RobotGeometry::create(const RobotModel& model,
                                            const RobotGeometryOptions& options) {
  RobotGeometry geometry;
  geometry.model_ = &model;
  geometry.link_sets_.resize(model.links().size());
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    const Link& link = model.link(l);
    for (const CollisionShape& shape : link.collision) {
      auto pieces = shape_pieces(shape, link.name, options);
      if (!pieces) return std::unexpected(pieces.error());
      for (ConvexPolyhedron& piece : *pieces) geometry.link_sets_[l].add(std::move(piece));
    }
    if (!geometry.link_sets_[l].empty()) geometry.links_with_geometry_.push_back(l);
  }
  geometry.centers_.assign(model.links().size(), Eigen::Vector3d::Zero());
  geometry.radii_.assign(model.links().size(), 0.0);
  for (int l : geometry.links_with_geometry_) {
    const ConvexSet& set = geometry.link_sets_[l];
    const Eigen::Vector3d c = set.local_aabb().center();
    double r = 0.0;
    for (const ConvexPolyhedron& piece : set.pieces()) {
      for (const Eigen::Vector3d& v : piece.vertices()) r = std::max(r, (v - c).norm());
    }
    geometry.centers_[l] = c;
    geometry.radii_[l] = r;
  }
  return geometry;
}

void RobotGeometry::place(const Pose& X_WB, const Eigen::VectorXd& q,
                          std::vector<ConvexSet>& placed) const {
  thread_local std::vector<Pose> poses;
  forward_kinematics(*model_, q, poses);
  placed.resize(link_sets_.size());
  for (int l : links_with_geometry_) {
    placed[l] = link_sets_[l];
    Pose X_WL = X_WB * poses[l];
    // Products of many rotations drift from orthonormal by ~1e-15; the geometry layer checks
    // orthonormality at 1e-6, so this never fails for a finite q.
    if (!placed[l].set_pose(X_WL)) {
      throw std::invalid_argument(
          fmt::format("RobotGeometry::place: invalid pose of link '{}'", model_->link(l).name));
    }
  }
}

}  // namespace kvp::geometry
