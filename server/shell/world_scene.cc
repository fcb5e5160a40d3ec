#include "server/shell/world_scene.h"

#include <sstream>

#include <fmt/format.h>

#include "geometry/shapes.h"

namespace kvp::server {

namespace g = kvp::geometry;

std::expected<g::ConvexSet, std::string> shape_from_text(const std::string& shape) {
  std::istringstream in(shape);
  std::string kind;
  in >> kind;
  if (kind == "box") {
    double x = 0, y = 0, z = 0;
    if (!(in >> x >> y >> z)) return std::unexpected(fmt::format("'{}': box X Y Z", shape));
    auto box = g::make_box({x / 2, y / 2, z / 2});
    if (!box) return std::unexpected(fmt::format("'{}': {}", shape, box.error().message));
    return g::ConvexSet({*box});
  }
  if (kind == "cylinder") {
    double r = 0, h = 0;
    if (!(in >> r >> h)) return std::unexpected(fmt::format("'{}': cylinder R H", shape));
    auto cyl = g::make_cylinder(r, h / 2);
    if (!cyl) return std::unexpected(fmt::format("'{}': {}", shape, cyl.error().message));
    return g::ConvexSet({*cyl});
  }
  return std::unexpected(fmt::format("'{}': unknown shape (box X Y Z, cylinder R H)", shape));
}

std::expected<g::ConvexSet, std::string> object_set(const msg::ObjectState& o) {
  auto set = shape_from_text(o.shape);
  if (!set) return std::unexpected(fmt::format("{}: {}", o.id, set.error()));
  const auto& p = o.pose;
  auto pose = g::make_pose(
      {p.position.x, p.position.y, p.position.z},
      Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z));
  if (!pose || !set->set_pose(*pose)) return std::unexpected(fmt::format("{}: invalid pose", o.id));
  return set;
}

WorldScene scene_from_world(const msg::WorldState& world) {
  WorldScene out;
  for (const auto& o : world.objects) {
    auto set = object_set(o);
    if (!set) {
      out.skipped.push_back(set.error());
      continue;
    }
    if (auto ok = out.scene.add(o.id, std::move(*set), g::Role::kMovable); !ok) {
      out.skipped.push_back(fmt::format("{}: {}", o.id, ok.error().message));
    }
  }
  for (const auto& r : world.robots) {
    // A Robotino-sized footprint: 0.45 m across, 0.3 m high.
    auto base = g::make_box({0.225, 0.225, 0.15});
    auto pose = g::make_pose(
        {r.base_pose.x, r.base_pose.y, 0.15},
        Eigen::Quaterniond(Eigen::AngleAxisd(r.base_pose.theta, Eigen::Vector3d::UnitZ())));
    if (!base || !pose) continue;
    auto set = g::ConvexSet::create({*base}, *pose);
    if (set) (void)out.scene.add("robot:" + r.id, std::move(*set), g::Role::kRobot);
  }
  return out;
}

}  // namespace kvp::server
