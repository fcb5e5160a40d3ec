// ConvexPolyhedron: a bounded convex polytope in both representations, vertices (V) and face
// planes (H), built by qhull. Units: metres. Coordinates are in the frame of whatever owns the
// polyhedron (a ConvexSet's local frame, or the world for free pieces).
//
// Ownership: a ConvexPolyhedron is an immutable value with shared storage. Copying one copies a
// shared_ptr, never the vertices; nothing can modify a polyhedron after it is built, so copies may
// be used from any number of threads at once.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "geometry/error.h"
#include "geometry/pose.h"

namespace kvp::geometry {

using Aabb = Eigen::AlignedBox3d;

// Half-space {x : normal . x <= offset}; normal is unit length and points out of the polyhedron.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  // > 0 outside, < 0 inside, in metres.
  double signed_distance(const Eigen::Vector3d& p) const { return normal.dot(p) - offset; }
};

struct HullOptions {
  // Hulls with less volume than this (m^3) are rejected with kDegenerate. Default: 1 mm^3 / 1000.
  double min_volume = 1e-12;
  // Hulls thinner than this in any direction (m) are rejected with kDegenerate.
  double min_thickness = 1e-7;
};

namespace detail {
struct ConvexData;  // defined in geometry/src (holds the FCL shape); opaque to users
}

class ConvexPolyhedron {
 public:
  // The convex hull of `points` (qhull). Errors: kNonFinite for NaN/inf coordinates,
  // kTooFewPoints for fewer than 4 points, kDegenerate for zero-volume (coplanar/collinear) sets.
  static Result<ConvexPolyhedron> from_points(std::span<const Eigen::Vector3d> points,
                                              const HullOptions& options = {});

  // The intersection of half-spaces (each {n.x <= d}, n need not be unit). `interior` must be
  // strictly inside all of them. Errors: kDegenerate if empty/unbounded/flat, kInvalidArgument if
  // `interior` is not strictly inside.
  static Result<ConvexPolyhedron> from_planes(std::span<const Plane> planes,
                                              const Eigen::Vector3d& interior,
                                              const HullOptions& options = {});

  // Hull vertices (only extreme points; interior and duplicate input points are dropped).
  const std::vector<Eigen::Vector3d>& vertices() const;
  // Faces as vertex-index polygons, counter-clockwise seen from outside; faces()[i] lies on
  // planes()[i].
  const std::vector<std::vector<int>>& faces() const;
  const std::vector<Plane>& planes() const;
  // Fan triangulation of faces(), counter-clockwise seen from outside.
  const std::vector<std::array<int, 3>>& triangles() const;

  std::size_t vertex_count() const { return vertices().size(); }
  double volume() const;
  double surface_area() const;
  Eigen::Vector3d centroid() const;  // centre of mass (uniform density)
  Aabb aabb() const;                 // in the polyhedron's own frame
  Aabb aabb(
      const Pose& pose) const;  // of the polyhedron moved by `pose` (exact, from the vertices)

  // The polyhedron moved by `pose` (vertices and planes transformed exactly; no new hull).
  // Errors: those of validate_pose.
  Result<ConvexPolyhedron> transformed(const Pose& pose) const;

  // True when every face plane has signed distance <= tolerance at p.
  bool contains(const Eigen::Vector3d& p, double tolerance = 0.0) const;
  // max over faces of the plane's signed distance: <= 0 inside; outside it is a lower bound on the
  // Euclidean distance to the polyhedron (exact in front of a face).
  double plane_distance(const Eigen::Vector3d& p) const;
  // Euclidean distance from p to the polyhedron (0 inside).
  double distance(const Eigen::Vector3d& p) const;

  // Conservative inflation: every face plane pushed out by r (>= 0), hull recomputed. Contains the
  // Minkowski sum with a ball of radius r (equals it on faces; overshoots at sharp vertices).
  Result<ConvexPolyhedron> inflated(double r) const;

  // At most max_vertices (>= 4) vertices, chosen greedily from this hull's vertices so that the
  // result is inside this polyhedron and as close to it as the greedy choice gets. If
  // `max_error` is given it receives the largest distance from a dropped vertex to the result.
  Result<ConvexPolyhedron> reduced(std::size_t max_vertices, double* max_error = nullptr) const;

  // Internal: the shared immutable data (FCL shape included). Not part of the stable API.
  const detail::ConvexData& data() const { return *data_; }
  const std::shared_ptr<const detail::ConvexData>& shared_data() const { return data_; }

 private:
  explicit ConvexPolyhedron(std::shared_ptr<const detail::ConvexData> data)
      : data_(std::move(data)) {}
  friend struct detail::ConvexData;
  std::shared_ptr<const detail::ConvexData> data_;
};

}  // namespace kvp::geometry
