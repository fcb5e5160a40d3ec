// ConvexSet: a rigid body as convex pieces (in the set's local frame) plus the set's pose in the
// world (p_world = pose * p_local). This is the unit every query takes.
//
// Ownership: the pieces are shared immutable ConvexPolyhedron handles, so copying a ConvexSet
// (or calling with_pose) copies handles and a pose, never geometry. A ConvexSet itself is a plain
// value: concurrent const use is safe, mutation (set_pose, add) needs external synchronisation.
#pragma once

#include <cstddef>
#include <vector>

#include "geometry/convex.h"
#include "geometry/pose.h"

namespace kvp::geometry {

class ConvexSet {
 public:
  ConvexSet() = default;
  explicit ConvexSet(std::vector<ConvexPolyhedron> pieces) : pieces_(std::move(pieces)) {}
  // With a pose; errors of validate_pose.
  static Result<ConvexSet> create(std::vector<ConvexPolyhedron> pieces, const Pose& pose);

  const std::vector<ConvexPolyhedron>& pieces() const { return pieces_; }
  std::size_t size() const { return pieces_.size(); }
  bool empty() const { return pieces_.empty(); }
  const Pose& pose() const { return pose_; }

  // Errors of validate_pose; the pose is unchanged on error.
  Result<void> set_pose(const Pose& pose);
  // A copy at another pose, sharing the pieces.
  Result<ConvexSet> with_pose(const Pose& pose) const;
  // Adds a piece given in the local frame.
  void add(ConvexPolyhedron piece) { pieces_.push_back(std::move(piece)); }

  Aabb local_aabb() const;  // empty box when there are no pieces
  Aabb world_aabb() const;
  // Sum of the pieces' volumes (overlaps between pieces are counted twice).
  double volume() const;
  std::size_t vertex_count() const;
  // Every piece moved into the world frame (new geometry); pose of the result: identity.
  ConvexSet in_world() const;

 private:
  std::vector<ConvexPolyhedron> pieces_;
  Pose pose_ = Pose::Identity();
};

}  // namespace kvp::geometry
