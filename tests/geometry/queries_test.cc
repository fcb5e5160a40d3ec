#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "geometry/queries.h"
#include "geometry/scene.h"
#include "geometry/shapes.h"

namespace kvp::geometry {
namespace {

Pose at(double x, double y, double z) { return make_translation(x, y, z); }
Pose rot_z(double angle, double x = 0, double y = 0, double z = 0) {
  Pose p = at(x, y, z);
  p.rotate(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
  return p;
}
ConvexSet set_of(const ConvexPolyhedron& p, const Pose& pose = Pose::Identity()) {
  return *ConvexSet::create({p}, pose);
}

const ConvexPolyhedron& unit_box() {  // 1 m cube (half extents 0.5)
  static const ConvexPolyhedron b = *make_box({0.5, 0.5, 0.5});
  return b;
}

TEST(PairQueries, BoxesSeparatedBy1mm) {
  const auto& b = unit_box();
  EXPECT_FALSE(collide(b, at(0, 0, 0), b, at(1.001, 0, 0)));
  EXPECT_NEAR(distance(b, at(0, 0, 0), b, at(1.001, 0, 0)), 0.001, 1e-6);
  auto info = distance_info(b, at(0, 0, 0), b, at(1.001, 0, 0));
  EXPECT_NEAR(info.distance, 0.001, 1e-6);
  EXPECT_NEAR(info.point_a.x(), 0.5, 1e-6);
  EXPECT_NEAR(info.point_b.x(), 0.501, 1e-6);
  EXPECT_FALSE(penetration(b, at(0, 0, 0), b, at(1.001, 0, 0)));
}

TEST(PairQueries, BoxesOverlapAndTouch) {
  const auto& b = unit_box();
  EXPECT_TRUE(collide(b, at(0, 0, 0), b, at(0.99, 0, 0)));
  EXPECT_EQ(distance(b, at(0, 0, 0), b, at(0.99, 0, 0)), 0.0);
  auto pen = penetration(b, at(0, 0, 0), b, at(0.99, 0, 0));
  ASSERT_TRUE(pen);
  EXPECT_NEAR(pen->depth, 0.01, 1e-4);
  EXPECT_NEAR(std::abs(pen->normal.x()), 1.0, 1e-3);
  // Touching within 1 um: distance 0 up to the solver tolerance.
  EXPECT_LT(distance(b, at(0, 0, 0), b, at(1.0 + 1e-7, 0, 0)), 1e-6);
  EXPECT_TRUE(collide(b, at(0, 0, 0), b, at(1.0 - 1e-6, 0, 0)));
}

TEST(PairQueries, RotatedBox) {
  const auto& b = unit_box();
  // A cube rotated 45 deg about z reaches sqrt(2)/2 along x.
  const double reach = std::sqrt(2.0) / 2;
  EXPECT_TRUE(collide(b, rot_z(M_PI / 4), b, at(0.5 + reach - 0.001, 0, 0)));
  EXPECT_FALSE(collide(b, rot_z(M_PI / 4), b, at(0.5 + reach + 0.001, 0, 0)));
  EXPECT_NEAR(distance(b, rot_z(M_PI / 4), b, at(0.5 + reach + 0.001, 0, 0)), 0.001, 1e-6);
}

TEST(PairQueries, Cylinders) {
  auto c = *make_cylinder(0.1, 0.5, 32);  // inscribed 32-gon: vertex at radius 0.1 along +x
  EXPECT_FALSE(collide(c, at(0, 0, 0), c, at(0.201, 0, 0)));
  EXPECT_TRUE(collide(c, at(0, 0, 0), c, at(0.199, 0, 0)));
  EXPECT_NEAR(distance(c, at(0, 0, 0), c, at(0.201, 0, 0)), 0.001, 1e-6);
}

TEST(SetQueries, LShapeNotch) {
  // L: bars [0,1]x[0,0.2] and [0,0.2]x[0.2,1]; a 0.2 box in the notch at (0.6, 0.6) is free.
  auto l = *make_l_shape(1.0, 1.0, 0.2, 0.2);
  auto small = set_of(*make_box({0.1, 0.1, 0.1}), at(0.6, 0.6, 0));
  EXPECT_FALSE(collide(l, small));
  EXPECT_NEAR(distance(l, small).distance, 0.3, 1e-6);  // straight above the horizontal bar
  auto near = set_of(*make_box({0.1, 0.1, 0.1}), at(0.6, 0.301, 0));  // 1 mm above the bar
  EXPECT_FALSE(collide(l, near));
  EXPECT_NEAR(distance(l, near).distance, 0.001, 1e-6);
  auto hit = set_of(*make_box({0.1, 0.1, 0.1}), at(0.6, 0.299, 0));
  EXPECT_TRUE(collide(l, hit));
  // Its hull would collide: the set is not its hull.
  std::vector<Eigen::Vector3d> all;
  for (const auto& p : l.pieces()) all.insert(all.end(), p.vertices().begin(), p.vertices().end());
  auto hull = set_of(*ConvexPolyhedron::from_points(all));
  EXPECT_TRUE(collide(hull, small));
}

TEST(SetQueries, UShapeInsideOpening) {
  auto u = *make_u_shape(1.0, 1.0, 0.1, 0.2);  // opening (0.1, 0.9) x (0.1, 1.0)
  auto peg = set_of(*make_box({0.399, 0.2, 0.05}), at(0.5, 0.5, 0));
  EXPECT_FALSE(collide(u, peg));
  EXPECT_NEAR(distance(u, peg).distance, 0.001, 1e-6);
  auto wide = set_of(*make_box({0.401, 0.2, 0.05}), at(0.5, 0.5, 0));
  EXPECT_TRUE(collide(u, wide));
}

TEST(SetQueries, TorusHole) {
  auto torus = *make_torus(1.0, 0.2, 24, 12);
  // A rod through the hole (radius 0.5 < R - r = 0.8 minus polygon error) is free.
  auto rod = set_of(*make_cylinder(0.5, 2.0, 32));
  EXPECT_FALSE(collide(torus, rod));
  auto fat = set_of(*make_cylinder(0.85, 2.0, 32));
  EXPECT_TRUE(collide(torus, fat));
  // A small ball inside the tube collides; one in the centre does not.
  auto ball = *make_sphere_hull(0.05, 40);
  EXPECT_TRUE(collide(torus, set_of(ball, at(1.0, 0, 0))));
  EXPECT_FALSE(collide(torus, set_of(ball, at(0, 0, 0))));
}

TEST(Inclusion, NestedBoxes) {
  auto big = *make_box({1, 1, 1});
  auto small = set_of(*make_box({0.2, 0.2, 0.2}), at(0.5, 0.5, 0.5));
  EXPECT_TRUE(inside(small, big));
  auto out = set_of(*make_box({0.2, 0.2, 0.2}), at(0.81, 0.5, 0.5));
  EXPECT_FALSE(inside(out, big));
  EXPECT_TRUE(collide(out, set_of(big)));
  // Rotated: a 45 deg box fits only if its corners do.
  auto rotated = set_of(*make_box({0.75, 0.75, 0.2}), rot_z(M_PI / 4));
  EXPECT_FALSE(inside(rotated, big));  // corners at 0.75 * sqrt(2) = 1.06 > 1 along x and y
  EXPECT_TRUE(inside(set_of(*make_box({0.75, 0.75, 0.2})), big));
  auto rotated_small = set_of(*make_box({0.5, 0.5, 0.2}), rot_z(M_PI / 4));
  EXPECT_TRUE(inside(rotated_small, big));
  // Inclusion in a moved volume.
  EXPECT_TRUE(inside(small, big, at(0.1, 0, 0)));
  EXPECT_FALSE(inside(small, big, at(-0.4, 0, 0)));
}

TEST(Inclusion, SetOfVolumes) {
  auto u = *make_u_shape(1.0, 1.0, 0.2, 0.2);
  auto in_upright = set_of(*make_box({0.05, 0.05, 0.05}), at(0.1, 0.6, 0));
  EXPECT_TRUE(inside(in_upright, u));
  auto in_opening = set_of(*make_box({0.05, 0.05, 0.05}), at(0.5, 0.6, 0));
  EXPECT_FALSE(inside(in_opening, u));
}

TEST(SceneQueries, ExclusionsAndNames) {
  Scene scene;
  ASSERT_TRUE(scene.add("table", set_of(*make_box({1, 1, 0.05}), at(0, 0, -0.05))));
  ASSERT_TRUE(
      scene.add("cup", set_of(*make_cylinder(0.04, 0.05), at(0.3, 0, 0.05)), Role::kMovable));
  ASSERT_TRUE(scene.add("wall", set_of(*make_box({0.05, 1, 0.5}), at(2, 0, 0.5))));
  EXPECT_EQ(scene.size(), 3u);
  EXPECT_EQ(scene.names(), (std::vector<std::string>{"table", "cup", "wall"}));
  EXPECT_EQ(*scene.role("cup"), Role::kMovable);

  // A gripper block touching the cup and resting 1 mm above the table.
  auto gripper = set_of(*make_box({0.05, 0.05, 0.05}), at(0.3, 0.08, 0.051));
  EXPECT_TRUE(scene.collides(gripper));
  EXPECT_EQ(scene.colliding(gripper), std::vector<std::string>{"cup"});
  EXPECT_FALSE(scene.collides(gripper, {"cup"}));
  auto d = scene.distance(gripper, {"cup"});
  EXPECT_EQ(d.name, "table");
  EXPECT_NEAR(d.distance, 0.001, 1e-6);
  auto pen = scene.penetration(gripper);
  ASSERT_TRUE(pen);
  EXPECT_EQ(pen->name, "cup");
  EXPECT_GT(pen->info.depth, 0.0);
  EXPECT_FALSE(scene.penetration(gripper, {"cup"}));

  // Scene object vs the rest: the cup rests on the table (touching counts as contact).
  EXPECT_TRUE(*scene.collides("cup"));
  EXPECT_FALSE(*scene.collides("cup", {"table"}));
  EXPECT_EQ(scene.colliding_pairs(),
            (std::vector<std::pair<std::string, std::string>>{{"cup", "table"}}));

  // Moving an object updates the broad phase.
  ASSERT_TRUE(scene.set_pose("cup", at(1.95, 0, 0.5)));
  EXPECT_TRUE(*scene.collides("cup", {"table"}));
  EXPECT_FALSE(scene.collides(gripper));
  ASSERT_TRUE(scene.remove("wall"));
  EXPECT_FALSE(*scene.collides("cup", {"table"}));
  EXPECT_EQ(scene.find("wall"), nullptr);

  // Far-away query: distance is finite, max_distance prunes.
  auto far = set_of(*make_box({0.1, 0.1, 0.1}), at(0, 0, 5));
  EXPECT_NEAR(scene.distance(far, {"cup"}).distance, 4.9, 1e-6);
  auto to_cup = scene.distance(far);
  EXPECT_EQ(to_cup.name, "cup");
  // libccd's GJK stops early on this face-parallel pair (see geometry/README.md): 1 mm here.
  EXPECT_NEAR(to_cup.distance, std::hypot(1.81, 4.35), 2e-3);
  EXPECT_TRUE(std::isinf(scene.distance(far, {}, 1.0).distance));
}

TEST(SceneQueries, Inclusion) {
  Scene scene;
  ASSERT_TRUE(scene.add("shelf_space", set_of(*make_box({0.3, 0.2, 0.2}), at(1, 0, 1))));
  auto book = set_of(*make_box({0.1, 0.05, 0.15}), at(1.1, 0, 1));
  EXPECT_TRUE(*scene.inside(book, "shelf_space"));
  auto sticking_out = set_of(*make_box({0.1, 0.05, 0.15}), at(1.25, 0, 1));
  EXPECT_FALSE(*scene.inside(sticking_out, "shelf_space"));
  EXPECT_EQ(scene.inside(book, "nope").error().code, ErrorCode::kNotFound);
}

TEST(SceneErrors, BadInput) {
  Scene scene;
  auto box = set_of(unit_box());
  ASSERT_TRUE(scene.add("a", box));
  EXPECT_EQ(scene.add("a", box).error().code, ErrorCode::kDuplicateName);
  EXPECT_EQ(scene.add("", box).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(scene.add("empty", ConvexSet{}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(scene.remove("b").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(scene.set_pose("b", Pose::Identity()).error().code, ErrorCode::kNotFound);
  Pose nan = Pose::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_EQ(scene.set_pose("a", nan).error().code, ErrorCode::kNonFinite);
  EXPECT_EQ(scene.collides("b").error().code, ErrorCode::kNotFound);
  // Empty scene: no collision, infinite distance.
  Scene empty;
  EXPECT_FALSE(empty.collides(box));
  EXPECT_TRUE(std::isinf(empty.distance(box).distance));
}

}  // namespace
}  // namespace kvp::geometry

namespace kvp::geometry {
namespace {

TEST(PairQueries, ExactTouchIsZeroDistance) {
  // Exact contact is on the boundary of libccd's tolerance: collide may answer either way (here
  // faces touching: no; the cup resting on the table in ExclusionsAndNames: yes), distance is 0.
  const auto b = *make_box({0.5, 0.5, 0.5});
  EXPECT_LT(distance(b, make_translation(0, 0, 0), b, make_translation(1.0, 0, 0)), 1e-9);
  EXPECT_LT(distance(b, make_translation(0, 0, 0), b, make_translation(1.0, 1.0, 0)), 1e-9);
  EXPECT_TRUE(collide(b, make_translation(0, 0, 0), b, make_translation(1.0 - 1e-6, 0, 0)));
  EXPECT_FALSE(collide(b, make_translation(0, 0, 0), b, make_translation(1.0 + 1e-6, 0, 0)));
}

TEST(SceneQueries, ConcurrentConstQueriesAgree) {
  Scene scene;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(scene.add(
        "b" + std::to_string(i),
        *ConvexSet::create({*make_box({0.05, 0.05, 0.05})}, make_translation(0.2 * i, 0, 0))));
  }
  const auto probe = *make_sphere_hull(0.07, 20);
  std::vector<ConvexSet> queries;
  for (int k = 0; k < 200; ++k) {
    queries.push_back(*ConvexSet::create({probe}, make_translation(0.019 * k, 0.1, 0)));
  }
  std::vector<int> expected;
  for (const auto& q : queries) expected.push_back(scene.collides(q) ? 1 : 0);
  std::vector<std::vector<int>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep) {
        for (const auto& q : queries) got[t].push_back(scene.collides(q) ? 1 : 0);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    for (std::size_t i = 0; i < got[t].size(); ++i) {
      ASSERT_EQ(got[t][i], expected[i % expected.size()]);
    }
  }
  EXPECT_GT(std::count(expected.begin(), expected.end(), 1), 0);
  EXPECT_GT(std::count(expected.begin(), expected.end(), 0), 0);
}

}  // namespace
}  // namespace kvp::geometry

namespace kvp::geometry {
namespace {

TEST(PairQueries, DistanceLowerBoundBracketsTheTruth) {
  // The face-parallel case where libccd stops early (README): the true distance is
  // hypot(1.81, 4.35); the reported one is up to ~1 mm larger, the lower bound not above it.
  const auto cup = *make_cylinder(0.04, 0.05);
  const auto box = *make_box({0.1, 0.1, 0.1});
  const auto info =
      distance_info(box, make_translation(0, 0, 5), cup, make_translation(1.95, 0, 0.5));
  const double truth = std::hypot(1.81, 4.35);
  EXPECT_GE(info.distance, truth - 1e-9);
  EXPECT_LE(info.lower_bound, truth + 1e-9);
  EXPECT_GT(info.lower_bound, 0.0);
  // A clean case is tight.
  const auto clean =
      distance_info(box, make_translation(0, 0, 0), box, make_translation(0.3, 0, 0));
  EXPECT_NEAR(clean.distance, 0.1, 1e-9);
  EXPECT_NEAR(clean.lower_bound, 0.1, 1e-9);
}

}  // namespace
}  // namespace kvp::geometry
