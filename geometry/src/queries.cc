#include "geometry/queries.h"

#include <cmath>
#include <limits>

#include "fcl_bridge.h"

namespace kvp::geometry {

using detail::geom;

bool collide(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b, const Pose& pb) {
  return detail::fcl_collide(geom(a), pa, geom(b), pb);
}

double distance(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b,
                const Pose& pb) {
  return detail::fcl_distance(geom(a), pa, geom(b), pb, false).distance;
}

DistanceInfo distance_info(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b,
                           const Pose& pb) {
  return detail::convex_distance(a, pa, b, pb);
}

std::optional<PenetrationInfo> penetration(const ConvexPolyhedron& a, const Pose& pa,
                                           const ConvexPolyhedron& b, const Pose& pb) {
  return detail::fcl_penetration(geom(a), pa, geom(b), pb);
}

namespace {

std::vector<Aabb> world_boxes(const ConvexSet& s) {
  std::vector<Aabb> boxes;
  boxes.reserve(s.size());
  for (const auto& p : s.pieces()) boxes.push_back(p.aabb(s.pose()));
  return boxes;
}

double box_distance(const Aabb& a, const Aabb& b) {
  const Eigen::Vector3d gap =
      (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

}  // namespace

bool collide(const ConvexSet& a, const ConvexSet& b) {
  const auto ba = world_boxes(a), bb = world_boxes(b);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (!ba[i].intersects(bb[j])) continue;
      if (detail::fcl_collide(geom(a.pieces()[i]), a.pose(), geom(b.pieces()[j]), b.pose())) {
        return true;
      }
    }
  }
  return false;
}

DistanceInfo distance(const ConvexSet& a, const ConvexSet& b) {
  const auto ba = world_boxes(a), bb = world_boxes(b);
  DistanceInfo best;
  double min_lower = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (box_distance(ba[i], bb[j]) >= best.distance) continue;
      auto d = detail::convex_distance(a.pieces()[i], a.pose(), b.pieces()[j], b.pose());
      // Pairs skipped by the box test are at least best.distance apart; examined ones at least
      // their own lower bound.
      min_lower = std::min(min_lower, d.lower_bound);
      if (d.distance < best.distance) {
        best = d;
        best.piece_a = i;
        best.piece_b = j;
      }
      if (best.distance <= 0) {
        best.lower_bound = 0.0;
        return best;
      }
    }
  }
  if (std::isfinite(best.distance)) best.lower_bound = std::min(min_lower, best.distance);
  return best;
}

std::optional<PenetrationInfo> penetration(const ConvexSet& a, const ConvexSet& b) {
  const auto ba = world_boxes(a), bb = world_boxes(b);
  std::optional<PenetrationInfo> best;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (!ba[i].intersects(bb[j])) continue;
      auto p =
          detail::fcl_penetration(geom(a.pieces()[i]), a.pose(), geom(b.pieces()[j]), b.pose());
      if (p && (!best || p->depth > best->depth)) {
        best = p;
        best->piece_a = i;
        best->piece_b = j;
      }
    }
  }
  return best;
}

bool inside(const ConvexSet& set, const ConvexPolyhedron& volume, const Pose& volume_pose,
            double tolerance) {
  const Pose to_volume = volume_pose.inverse() * set.pose();
  for (const auto& piece : set.pieces()) {
    for (const auto& v : piece.vertices()) {
      if (!volume.contains(to_volume * v, tolerance)) return false;
    }
  }
  return true;
}

bool inside(const ConvexSet& set, const ConvexSet& volumes, double tolerance) {
  const Pose to_volumes = volumes.pose().inverse() * set.pose();
  for (const auto& piece : set.pieces()) {
    bool covered = false;
    for (const auto& vol : volumes.pieces()) {
      bool all = true;
      for (const auto& v : piece.vertices()) {
        if (!vol.contains(to_volumes * v, tolerance)) {
          all = false;
          break;
        }
      }
      if (all) {
        covered = true;
        break;
      }
    }
    if (!covered) return false;
  }
  return true;
}

}  // namespace kvp::geometry
