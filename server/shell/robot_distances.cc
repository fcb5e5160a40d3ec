#include "server/shell/robot_distances.h"

#include <set>
#include <utility>

#include "server/engine/dispatch.h"

namespace kvp::server {
namespace {

bool newer(const msg::Time& a, const msg::Time& b) {
  return std::pair(a.sec, a.nanosec) > std::pair(b.sec, b.nanosec);
}

// The newest reported value per id.
template <class T>
struct Latest {
  std::map<std::string, std::pair<msg::Time, T>> by_id;
  void offer(const std::string& id, const msg::Time& stamp, const T& value) {
    auto at = by_id.find(id);
    if (at == by_id.end() || newer(stamp, at->second.first)) by_id[id] = {stamp, value};
  }
};

}  // namespace

std::map<std::string, double> robot_distances(const WorldView& world,
                                              const std::vector<std::string>& robots,
                                              const std::vector<std::string>& task_names) {
  const std::set<std::string> wanted_robots(robots.begin(), robots.end());
  const std::set<std::string> wanted_objects(task_names.begin(), task_names.end());
  Latest<msg::Pose2D> bases;
  Latest<std::pair<double, double>> objects;
  for (const auto& [source, state] : world) {
    for (const auto& r : state.robots) {
      if (wanted_robots.contains(r.id)) bases.offer(r.id, state.stamp, r.base_pose);
    }
    for (const auto& o : state.objects) {
      if (wanted_objects.contains(o.id)) {
        objects.offer(o.id, state.stamp, {o.pose.position.x, o.pose.position.y});
      }
    }
  }
  std::vector<std::pair<double, double>> points;
  for (const auto& [id, entry] : objects.by_id) points.push_back(entry.second);
  std::map<std::string, double> out;
  for (const auto& [id, entry] : bases.by_id) {
    if (auto d = dispatch::nearest_distance(entry.second.x, entry.second.y, points)) out[id] = *d;
  }
  return out;
}

}  // namespace kvp::server
