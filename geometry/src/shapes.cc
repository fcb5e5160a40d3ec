#include "geometry/shapes.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace kvp::geometry {
namespace {

bool positive(double x) { return std::isfinite(x) && x > 0; }

Result<ConvexPolyhedron> box_between(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) {
    pts.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  return ConvexPolyhedron::from_points(pts);
}

}  // namespace

Result<ConvexPolyhedron> make_box(const Eigen::Vector3d& half_extents) {
  if (!positive(half_extents.x()) || !positive(half_extents.y()) || !positive(half_extents.z())) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("box half extents must be finite and > 0, got ({}, {}, {})",
                                  half_extents.x(), half_extents.y(), half_extents.z()));
  }
  return box_between(-half_extents, half_extents);
}

Result<ConvexPolyhedron> make_cylinder(double radius, double half_length, std::size_t segments) {
  if (!positive(radius) || !positive(half_length) || segments < 3) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("cylinder needs radius > 0, half length > 0, segments >= 3; got "
                                  "{}, {}, {}",
                                  radius, half_length, segments));
  }
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t i = 0; i < segments; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(segments);
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), -half_length);
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), half_length);
  }
  return ConvexPolyhedron::from_points(pts);
}

Result<ConvexPolyhedron> make_sphere_hull(double radius, std::size_t vertices) {
  if (!positive(radius) || vertices < 4) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("sphere hull needs radius > 0 and >= 4 vertices; got {}, {}",
                                  radius, vertices));
  }
  std::vector<Eigen::Vector3d> pts;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < vertices; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(vertices);
    const double r = std::sqrt(1.0 - z * z);
    const double a = golden * static_cast<double>(i);
    pts.emplace_back(radius * r * std::cos(a), radius * r * std::sin(a), radius * z);
  }
  return ConvexPolyhedron::from_points(pts);
}

Result<ConvexSet> make_l_shape(double length, double height, double w, double thickness) {
  if (!positive(length) || !positive(height) || !positive(w) || !positive(thickness) ||
      w >= length || w >= height) {
    return make_error(ErrorCode::kInvalidArgument,
                      "L shape needs sizes > 0 and bar width < length and height");
  }
  const double t = thickness / 2;
  auto a = box_between({0, 0, -t}, {length, w, t});
  auto b = box_between({0, w, -t}, {w, height, t});
  if (!a || !b) return std::unexpected(a ? b.error() : a.error());
  return ConvexSet({*a, *b});
}

Result<ConvexSet> make_u_shape(double length, double height, double w, double thickness) {
  if (!positive(length) || !positive(height) || !positive(w) || !positive(thickness) ||
      2 * w >= length || w >= height) {
    return make_error(ErrorCode::kInvalidArgument,
                      "U shape needs sizes > 0, 2 * bar width < length and bar width < height");
  }
  const double t = thickness / 2;
  auto a = box_between({0, 0, -t}, {length, w, t});
  auto b = box_between({0, w, -t}, {w, height, t});
  auto c = box_between({length - w, w, -t}, {length, height, t});
  if (!a || !b || !c) return make_error(ErrorCode::kInternal, "U shape piece failed");
  return ConvexSet({*a, *b, *c});
}

Result<ConvexSet> make_torus(double major_radius, double minor_radius, std::size_t segments,
                             std::size_t tube_segments) {
  if (!positive(major_radius) || !positive(minor_radius) || minor_radius >= major_radius ||
      segments < 3 || tube_segments < 3) {
    return make_error(ErrorCode::kInvalidArgument,
                      "torus needs R > r > 0, segments >= 3 and tube segments >= 3");
  }
  auto section = [&](double phi, std::vector<Eigen::Vector3d>& out) {
    for (std::size_t j = 0; j < tube_segments; ++j) {
      const double th =
          2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(tube_segments);
      const double rr = major_radius + minor_radius * std::cos(th);
      out.emplace_back(rr * std::cos(phi), rr * std::sin(phi), minor_radius * std::sin(th));
    }
  };
  std::vector<ConvexPolyhedron> pieces;
  for (std::size_t i = 0; i < segments; ++i) {
    std::vector<Eigen::Vector3d> pts;
    const double step = 2 * std::numbers::pi / static_cast<double>(segments);
    section(step * static_cast<double>(i), pts);
    section(step * static_cast<double>(i + 1), pts);
    auto p = ConvexPolyhedron::from_points(pts);
    if (!p) return std::unexpected(p.error());
    pieces.push_back(std::move(*p));
  }
  return ConvexSet(std::move(pieces));
}

}  // namespace kvp::geometry
