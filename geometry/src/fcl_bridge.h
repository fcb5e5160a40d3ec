// Internal: narrow-phase calls into FCL, always with GST_LIBCCD.
#pragma once

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <optional>

#include "convex_data.h"
#include "geometry/queries.h"

namespace kvp::geometry::detail {

inline const fcl::CollisionRequestd& bool_request() {
  static const fcl::CollisionRequestd req = [] {
    fcl::CollisionRequestd r;
    r.num_max_contacts = 1;
    r.enable_contact = false;
    r.gjk_solver_type = fcl::GST_LIBCCD;
    return r;
  }();
  return req;
}

inline const fcl::CollisionRequestd& contact_request() {
  static const fcl::CollisionRequestd req = [] {
    fcl::CollisionRequestd r;
    r.num_max_contacts = 1;
    r.enable_contact = true;
    r.gjk_solver_type = fcl::GST_LIBCCD;
    return r;
  }();
  return req;
}

inline const fcl::DistanceRequestd& distance_request(bool nearest_points) {
  static const fcl::DistanceRequestd plain = [] {
    fcl::DistanceRequestd r;
    r.enable_nearest_points = false;
    r.enable_signed_distance = false;
    r.gjk_solver_type = fcl::GST_LIBCCD;
    return r;
  }();
  static const fcl::DistanceRequestd points = [] {
    fcl::DistanceRequestd r;
    r.enable_nearest_points = true;
    r.enable_signed_distance = false;
    r.gjk_solver_type = fcl::GST_LIBCCD;
    return r;
  }();
  return nearest_points ? points : plain;
}

inline bool fcl_collide(const fcl::CollisionGeometryd* a, const fcl::Transform3d& ta,
                        const fcl::CollisionGeometryd* b, const fcl::Transform3d& tb) {
  fcl::CollisionResultd res;
  return fcl::collide(a, ta, b, tb, bool_request(), res) > 0;
}

inline DistanceInfo fcl_distance(const fcl::CollisionGeometryd* a, const fcl::Transform3d& ta,
                                 const fcl::CollisionGeometryd* b, const fcl::Transform3d& tb,
                                 bool nearest_points) {
  fcl::DistanceResultd res;
  const double d = fcl::distance(a, ta, b, tb, distance_request(nearest_points), res);
  DistanceInfo info;
  if (d <= 0) {  // libccd reports overlap as a negative distance
    info.distance = 0.0;
    if (nearest_points) {
      fcl::CollisionResultd cres;
      if (fcl::collide(a, ta, b, tb, contact_request(), cres) > 0) {
        info.point_a = info.point_b = cres.getContact(0).pos;
      }
    }
  } else {
    info.distance = d;
    if (nearest_points) {
      info.point_a = res.nearest_points[0];
      info.point_b = res.nearest_points[1];
    }
  }
  return info;
}

// Separation of two convex shapes along the unit direction n (a towards b): a lower bound on
// their distance whenever it is positive.
inline double support_gap(const fcl::Convexd& a, const fcl::Transform3d& ta, const fcl::Convexd& b,
                          const fcl::Transform3d& tb, const Eigen::Vector3d& n) {
  const Eigen::Vector3d na = ta.linear().transpose() * n;
  const Eigen::Vector3d nb = tb.linear().transpose() * n;
  double max_a = -std::numeric_limits<double>::infinity();
  for (const auto& v : a.getVertices()) max_a = std::max(max_a, na.dot(v));
  double min_b = std::numeric_limits<double>::infinity();
  for (const auto& v : b.getVertices()) min_b = std::min(min_b, nb.dot(v));
  return (min_b + n.dot(tb.translation())) - (max_a + n.dot(ta.translation()));
}

inline DistanceInfo convex_distance(const ConvexPolyhedron& a, const fcl::Transform3d& ta,
                                    const ConvexPolyhedron& b, const fcl::Transform3d& tb) {
  DistanceInfo info = fcl_distance(a.data().fcl.get(), ta, b.data().fcl.get(), tb, true);
  if (info.distance > 0) {
    const Eigen::Vector3d dir = info.point_b - info.point_a;
    const double len = dir.norm();
    info.lower_bound =
        len > 0 ? std::clamp(support_gap(*a.data().fcl, ta, *b.data().fcl, tb, dir / len), 0.0,
                             info.distance)
                : 0.0;
  }
  return info;
}

inline std::optional<PenetrationInfo> fcl_penetration(const fcl::CollisionGeometryd* a,
                                                      const fcl::Transform3d& ta,
                                                      const fcl::CollisionGeometryd* b,
                                                      const fcl::Transform3d& tb) {
  fcl::CollisionResultd res;
  if (fcl::collide(a, ta, b, tb, contact_request(), res) == 0) return std::nullopt;
  const auto& c = res.getContact(0);
  PenetrationInfo p;
  p.depth = std::max(0.0, c.penetration_depth);
  p.normal = c.normal;
  p.position = c.pos;
  return p;
}

inline const fcl::CollisionGeometryd* geom(const ConvexPolyhedron& p) { return p.data().fcl.get(); }

}  // namespace kvp::geometry::detail
