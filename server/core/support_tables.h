#pragma once
/// @file
/// The tables of a world that names support surfaces but not their size (a world-state sample:
/// objects with shapes and poses, named locations), for pictures (kvp-scene).
///
/// A world state says where things rest, not what holds them: a table is inferred from the
/// evidence for it. Evidence points, lowest first:
///  - every object that is not held and rests neither on the floor (bottom below `floor_height`)
///    nor on another object (bottom within `touch` of another's top, footprints overlapping):
///    a surface at its bottom, as wide as its footprint;
///  - every named location: the place an object's pose (its centre) goes, as the simulator's
///    `place` does, so a surface `typical half height` below it (the median of the objects' half
///    heights), a typical object's footprint wide.
/// A point joins the first table whose top is within `touch` of its surface and whose footprint
/// is within `join_distance` horizontally; a point above a table's footprint and higher than
/// its top is a stacking level (a block on a block), not a table; otherwise it starts a table.
/// Each table is a box from the floor to its top, its footprint the points' footprints grown by
/// `margin` on every side, named "table_<the first location on it>" (world order), or
/// "table_<the first object on it>" when no location is. World frame, metres, z up.
/// Thread safety: a pure function.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/convex_set.h"

namespace kvp::server::core {

struct SupportObject {
  std::string name;
  geometry::ConvexSet set;  ///< at its world pose
  bool held = false;        ///< held objects support nothing and rest on nothing
};

struct SupportLocation {
  std::string name;
  Eigen::Vector3d position;  ///< world, m: where an object's centre goes
};

struct SupportOptions {
  double floor_height = 0.02;   ///< m: surfaces below this are the floor
  double touch = 0.01;          ///< m: surfaces this close in height are one
  double join_distance = 0.35;  ///< m: horizontal gap bridged within one table
  double margin = 0.05;         ///< m: table edge beyond the outermost point's footprint
};

struct SupportTable {
  std::string name;
  Eigen::Vector3d center;        ///< world, m
  Eigen::Vector3d half_extents;  ///< m; z: half the height, the table stands on the floor
  double top() const { return center.z() + half_extents.z(); }
};

std::vector<SupportTable> infer_support_tables(const std::vector<SupportObject>& objects,
                                               const std::vector<SupportLocation>& locations,
                                               const SupportOptions& options = {});

}  // namespace kvp::server::core
