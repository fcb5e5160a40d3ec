#include "geometry/convex_set.h"

namespace kvp::geometry {

Result<ConvexSet> ConvexSet::create(std::vector<ConvexPolyhedron> pieces, const Pose& pose) {
  ConvexSet set(std::move(pieces));
  auto ok = set.set_pose(pose);
  if (!ok) return std::unexpected(ok.error());
  return set;
}

Result<void> ConvexSet::set_pose(const Pose& pose) {
  auto ok = validate_pose(pose);
  if (!ok) return std::unexpected(ok.error());
  pose_ = pose;
  return {};
}

Result<ConvexSet> ConvexSet::with_pose(const Pose& pose) const {
  ConvexSet copy = *this;
  auto ok = copy.set_pose(pose);
  if (!ok) return std::unexpected(ok.error());
  return copy;
}

Aabb ConvexSet::local_aabb() const {
  Aabb box;
  for (const auto& p : pieces_) box.extend(p.aabb());
  return box;
}

Aabb ConvexSet::world_aabb() const {
  Aabb box;
  for (const auto& p : pieces_) box.extend(p.aabb(pose_));
  return box;
}

double ConvexSet::volume() const {
  double v = 0.0;
  for (const auto& p : pieces_) v += p.volume();
  return v;
}

std::size_t ConvexSet::vertex_count() const {
  std::size_t n = 0;
  for (const auto& p : pieces_) n += p.vertex_count();
  return n;
}

ConvexSet ConvexSet::in_world() const {
  std::vector<ConvexPolyhedron> moved;
  moved.reserve(pieces_.size());
  for (const auto& p : pieces_) moved.push_back(*p.transformed(pose_));  // pose_ is valid
  return ConvexSet(std::move(moved));
}

}  // namespace kvp::geometry
