// Scene: named ConvexSets with poses and roles, and the set-against-scene queries, through FCL's
// dynamic AABB tree broad phase (one leaf per piece) and GST_LIBCCD narrow phase.
//
// Ownership: the scene keeps its own ConvexSet values, whose pieces are shared handles: adding a
// set copies handles, never vertices; queries never copy geometry (a queried set's pieces are
// wrapped in FCL objects that point at the same shared shapes).
// Thread safety: const member functions may be called concurrently (queries on one scene take a
// lock: FCL was seen to race under concurrent queries); any mutation
// (add, remove, set_pose) must not overlap any other call on the same scene.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/queries.h"

namespace kvp::geometry {

// What an object is, for colouring exports (static grey, movable blue, swept red) and for callers
// that want to filter. Queries treat every role alike.
enum class Role { kStatic, kMovable, kRobot, kSwept, kViewCone };
std::string_view to_string(Role role);

// Names a query must ignore (e.g. the robot's own adjacent links, the held object). Names not in
// the scene are ignored.
using Exclusions = std::vector<std::string>;

struct SceneDistance {
  double distance = std::numeric_limits<double>::infinity();  // +inf when nothing to compare with
  std::string name;                                           // nearest scene object
  Eigen::Vector3d point_on_set = Eigen::Vector3d::Zero();     // world
  Eigen::Vector3d point_on_object = Eigen::Vector3d::Zero();  // world
};

struct ScenePenetration {
  std::string name;      // the scene object of the deepest contact
  PenetrationInfo info;  // a = the queried set, b = the scene object
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // Errors: kDuplicateName, kInvalidArgument for an empty name or a set without pieces.
  Result<void> add(std::string name, ConvexSet set, Role role = Role::kStatic);
  Result<void> remove(std::string_view name);                      // kNotFound
  Result<void> set_pose(std::string_view name, const Pose& pose);  // kNotFound, pose errors
  bool contains(std::string_view name) const;
  const ConvexSet* find(std::string_view name) const;  // nullptr when absent
  Result<Role> role(std::string_view name) const;
  std::vector<std::string> names() const;  // in insertion order
  std::size_t size() const;

  // --- a set (at its own pose) against every scene object not excluded ---
  bool collides(const ConvexSet& set, const Exclusions& exclude = {}) const;
  // Names of all objects the set overlaps (sorted).
  std::vector<std::string> colliding(const ConvexSet& set, const Exclusions& exclude = {}) const;
  // Objects farther than max_distance are not examined; if all are, distance = +inf.
  SceneDistance distance(const ConvexSet& set, const Exclusions& exclude = {},
                         double max_distance = std::numeric_limits<double>::infinity()) const;
  // The deepest overlap (empty when none).
  std::optional<ScenePenetration> penetration(const ConvexSet& set,
                                              const Exclusions& exclude = {}) const;

  // --- a scene object against the rest (itself always excluded); kNotFound ---
  Result<bool> collides(std::string_view name, const Exclusions& exclude = {}) const;
  Result<SceneDistance> distance(std::string_view name, const Exclusions& exclude = {}) const;

  // --- inclusion: the set inside the named object (each piece inside one of its pieces) ---
  Result<bool> inside(const ConvexSet& set, std::string_view volume_name,
                      double tolerance = 1e-9) const;

  // All pairs of distinct scene objects that overlap (names sorted within and across pairs).
  std::vector<std::pair<std::string, std::string>> colliding_pairs() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kvp::geometry
