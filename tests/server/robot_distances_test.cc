// The distance term of fleet dispatch from world states: nearest named object per robot, the
// newest report per id across sources, unplaced robots and objects left out; seeded random
// worlds against a direct computation.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "server/shell/robot_distances.h"

using namespace kvp;
using namespace kvp::server;

namespace {

msg::RobotState robot(const std::string& id, double x, double y) {
  msg::RobotState r;
  r.id = id;
  r.base_pose = {x, y, 0.3};
  return r;
}
msg::ObjectState object(const std::string& id, double x, double y) {
  msg::ObjectState o;
  o.id = id;
  o.pose.position = {x, y, 0.8};  // height is not part of the planar distance
  return o;
}

}  // namespace

TEST(RobotDistances, NearestNamedObjectNewestReportAndOnlyPlacedRobots) {
  WorldView world;
  auto& a = world["sim"];
  a.stamp = {10, 0};
  a.robots = {robot("r1", 0, 0), robot("r2", 10, 0), robot("r9", 1, 1)};
  a.objects = {object("c1", 3, 4), object("c2", 10, 1), object("wall", 0, 0)};
  auto& b = world["camera"];
  b.stamp = {12, 0};  // newer: its c2 wins over the simulator's
  b.objects = {object("c2", 10, 2)};
  const auto d = robot_distances(world, {"r1", "r2", "r3"}, {"c1", "c2", "source"});
  ASSERT_EQ(d.size(), 2u) << "r3 is nowhere, r9 was not asked about";
  EXPECT_DOUBLE_EQ(d.at("r1"), 5.0);  // c1 at (3,4); "wall" at (0,0) is not the task's
  EXPECT_DOUBLE_EQ(d.at("r2"), 2.0);  // c2 at (10,2), the camera's newer report
  EXPECT_TRUE(robot_distances(world, {"r1"}, {"nothing-placed"}).empty());
  EXPECT_TRUE(robot_distances({}, {"r1"}, {"c1"}).empty());
}

TEST(RobotDistances, RandomWorldsMatchTheDirectComputation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-20, 20);
  for (int round = 0; round < 300; ++round) {
    WorldView world;
    auto& s = world["w"];
    const int robots = 1 + static_cast<int>(rng() % 8), objects = static_cast<int>(rng() % 6);
    std::vector<std::string> robot_ids, names;
    for (int i = 0; i < robots; ++i) {
      robot_ids.push_back(fmt::format("r{}", i));
      if (rng() % 4 != 0) s.robots.push_back(robot(robot_ids.back(), coord(rng), coord(rng)));
    }
    for (int i = 0; i < objects; ++i) {
      s.objects.push_back(object(fmt::format("o{}", i), coord(rng), coord(rng)));
      if (rng() % 2) names.push_back(s.objects.back().id);
    }
    names.push_back("not-an-object");
    const auto d = robot_distances(world, robot_ids, names);
    for (const auto& r : s.robots) {
      double best = INFINITY;
      for (const auto& o : s.objects) {
        if (std::find(names.begin(), names.end(), o.id) == names.end()) continue;
        best = std::min(
            best, std::hypot(o.pose.position.x - r.base_pose.x, o.pose.position.y - r.base_pose.y));
      }
      if (std::isinf(best)) {
        EXPECT_FALSE(d.contains(r.id)) << round;
      } else {
        ASSERT_TRUE(d.contains(r.id)) << round;
        EXPECT_NEAR(d.at(r.id), best, 1e-9) << round;
      }
    }
    EXPECT_LE(d.size(), s.robots.size());
  }
}
