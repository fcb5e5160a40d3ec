#include "server/core/support_tables.h"

#include <algorithm>
#include <limits>

namespace kvp::server::core {

namespace {

struct Point {
  double surface = 0.0;    // m: height of the surface it stands for
  Eigen::Vector2d lo, hi;  // footprint, world xy
  std::string location;    // "" for an object's point
  std::string object;
  size_t order = 0;  // world order: locations first, then objects
};

struct Table {
  double top = 0.0;
  Eigen::Vector2d lo, hi;
  std::string location, object;
  size_t location_order = std::numeric_limits<size_t>::max();
  size_t object_order = std::numeric_limits<size_t>::max();
};

// Horizontal gap between two rectangles (0 when they overlap).
double gap(const Eigen::Vector2d& alo, const Eigen::Vector2d& ahi, const Eigen::Vector2d& blo,
           const Eigen::Vector2d& bhi) {
  const Eigen::Vector2d d = (blo - ahi).cwiseMax(alo - bhi).cwiseMax(0.0);
  return d.norm();
}

bool overlap(const Eigen::Vector2d& alo, const Eigen::Vector2d& ahi, const Eigen::Vector2d& blo,
             const Eigen::Vector2d& bhi) {
  return (alo.array() < bhi.array()).all() && (blo.array() < ahi.array()).all();
}

}  // namespace

std::vector<SupportTable> infer_support_tables(const std::vector<SupportObject>& objects,
                                               const std::vector<SupportLocation>& locations,
                                               const SupportOptions& options) {
  std::vector<geometry::Aabb> boxes;
  std::vector<double> half_heights;
  Eigen::Vector2d typical_half(0.025, 0.025);
  std::vector<Eigen::Vector2d> halves;
  for (const auto& o : objects) {
    boxes.push_back(o.set.world_aabb());
    if (boxes.back().isEmpty()) continue;
    half_heights.push_back(boxes.back().sizes().z() / 2);
    halves.push_back(boxes.back().sizes().head<2>() / 2);
  }
  double typical_half_height = 0.0;
  if (!half_heights.empty()) {
    const size_t mid = half_heights.size() / 2;
    std::nth_element(half_heights.begin(), half_heights.begin() + mid, half_heights.end());
    typical_half_height = half_heights[mid];
    std::nth_element(halves.begin(), halves.begin() + mid, halves.end(),
                     [](const auto& a, const auto& b) { return a.norm() < b.norm(); });
    typical_half = halves[mid];
  }

  std::vector<Point> points;
  for (size_t i = 0; i < locations.size(); ++i) {
    const Eigen::Vector2d c = locations[i].position.head<2>();
    points.push_back({locations[i].position.z() - typical_half_height, c - typical_half,
                      c + typical_half, locations[i].name, "", i});
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& b = boxes[i];
    if (objects[i].held || b.isEmpty()) continue;
    const Eigen::Vector2d lo = b.min().head<2>(), hi = b.max().head<2>();
    bool on_object = false;
    for (size_t j = 0; j < objects.size() && !on_object; ++j) {
      if (j == i || objects[j].held || boxes[j].isEmpty()) continue;
      on_object = std::abs(boxes[j].max().z() - b.min().z()) <= options.touch &&
                  overlap(lo, hi, boxes[j].min().head<2>(), boxes[j].max().head<2>());
    }
    if (on_object) continue;
    points.push_back({b.min().z(), lo, hi, "", objects[i].name, locations.size() + i});
  }
  std::stable_sort(points.begin(), points.end(),
                   [](const Point& a, const Point& b) { return a.surface < b.surface; });

  std::vector<Table> tables;
  for (const Point& p : points) {
    if (p.surface < options.floor_height) continue;
    Table* join = nullptr;
    bool stacked = false;
    for (auto& t : tables) {
      if (std::abs(t.top - p.surface) <= options.touch &&
          gap(t.lo, t.hi, p.lo, p.hi) <= options.join_distance) {
        join = &t;
        break;
      }
      const Eigen::Vector2d centre = (p.lo + p.hi) / 2;
      if (p.surface > t.top && (centre.array() >= t.lo.array()).all() &&
          (centre.array() <= t.hi.array()).all()) {
        stacked = true;
      }
    }
    if (join == nullptr && stacked) continue;
    if (join == nullptr) {
      tables.push_back({p.surface, p.lo, p.hi, "", ""});
      join = &tables.back();
    }
    join->lo = join->lo.cwiseMin(p.lo);
    join->hi = join->hi.cwiseMax(p.hi);
    if (!p.location.empty() && p.order < join->location_order) {
      join->location_order = p.order;
      join->location = p.location;
    }
    if (!p.object.empty() && p.order < join->object_order) {
      join->object_order = p.order;
      join->object = p.object;
    }
  }

  std::vector<SupportTable> out;
  for (const auto& t : tables) {
    const Eigen::Vector2d lo = t.lo.array() - options.margin, hi = t.hi.array() + options.margin;
    SupportTable s;
    s.name = "table_" + (t.location.empty() ? t.object : t.location);
    s.center = Eigen::Vector3d((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, t.top / 2);
    s.half_extents = Eigen::Vector3d((hi.x() - lo.x()) / 2, (hi.y() - lo.y()) / 2, t.top / 2);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace kvp::server::core
