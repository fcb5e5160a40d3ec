#pragma once
// The geometric scene implied by a world-state sample: each object's shape ("box X Y Z" with
// full extents in metres, "cylinder R H" with radius and height) at its pose, and each robot's
// base as a box at its planar pose. Used to export what the server sees (kvp-scene) and by the
// geometric predicates.

#include <expected>
#include <string>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/scene.h"
#include "idl/msg/types.h"

namespace kvp::server {

/// Parses a shape reference; an error names the shape.
std::expected<geometry::ConvexSet, std::string> shape_from_text(const std::string& shape);

/// The object's shape at its pose; an error names the object and what is wrong.
std::expected<geometry::ConvexSet, std::string> object_set(const msg::ObjectState& object);

struct WorldScene {
  geometry::Scene scene;
  std::vector<std::string> skipped;  ///< objects whose shape could not be made, with reasons
};

/// Objects become movable sets, robot bases robot sets.
WorldScene scene_from_world(const msg::WorldState& world);

}  // namespace kvp::server
