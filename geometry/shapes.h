// Generated shapes with known answers (tests, benchmarks, simple scene objects). All are centred
// on the origin of their own frame unless stated; units metres. Bad sizes give kInvalidArgument.
#pragma once

#include <cstddef>

#include "geometry/convex.h"
#include "geometry/convex_set.h"

namespace kvp::geometry {

// Axis-aligned box with the given half extents (all > 0).
Result<ConvexPolyhedron> make_box(const Eigen::Vector3d& half_extents);
// Cylinder along z: a prism over a regular `segments`-gon inscribed in the circle of `radius`,
// from z = -half_length to +half_length. (Inscribed: inside the true cylinder by at most
// radius * (1 - cos(pi / segments)).)
Result<ConvexPolyhedron> make_cylinder(double radius, double half_length,
                                       std::size_t segments = 16);
// Points spread evenly on a sphere of `radius` (Fibonacci lattice), hulled: a convex piece with
// exactly `vertices` vertices (>= 4).
Result<ConvexPolyhedron> make_sphere_hull(double radius, std::size_t vertices);

// L shape in the xy plane, extruded by `thickness` along z (centred at z=0): a vertical bar
// [0,w]x[0,h] plus a horizontal bar [0,l]x[0,w], w = bar width. Two pieces.
Result<ConvexSet> make_l_shape(double length, double height, double bar_width, double thickness);
// U shape: a base [0,l]x[0,w] and two uprights [0,w]x[0,h] and [l-w,l]x[0,h]. Three pieces.
// The open inside of the U is (w, l-w) x (w, h).
Result<ConvexSet> make_u_shape(double length, double height, double bar_width, double thickness);
// Torus around z with major radius R and tube radius r (R > r > 0): `segments` convex pieces,
// each the hull of two tube cross-sections (regular `tube_segments`-gons).
Result<ConvexSet> make_torus(double major_radius, double minor_radius, std::size_t segments = 16,
                             std::size_t tube_segments = 8);

}  // namespace kvp::geometry
