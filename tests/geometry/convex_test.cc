#include <gtest/gtest.h>

#include "geometry/convex.h"
#include "geometry/shapes.h"

namespace kvp::geometry {
namespace {

TEST(Convex, BoxVolumeAndPlanes) {
  auto box = make_box({0.5, 1.0, 1.5});
  ASSERT_TRUE(box) << box.error().what();
  EXPECT_EQ(box->vertex_count(), 8u);
  EXPECT_EQ(box->planes().size(), 6u);
  EXPECT_NEAR(box->volume(), 6.0, 1e-12);
  EXPECT_NEAR(box->surface_area(), 2 * (1 * 2 + 1 * 3 + 2 * 3), 1e-12);
  EXPECT_TRUE(box->centroid().isZero(1e-12));
  EXPECT_TRUE(box->contains({0.49, 0.99, -1.49}));
  EXPECT_FALSE(box->contains({0.51, 0, 0}));
  EXPECT_NEAR(box->distance({1.5, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(box->distance({1.5, 2.0, 0}), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(box->distance({0, 0, 0}), 0.0);
  for (const auto& pl : box->planes()) EXPECT_NEAR(pl.normal.norm(), 1.0, 1e-12);
  EXPECT_EQ(box->triangles().size(), 12u);
}

TEST(Convex, HullDropsInteriorPoints) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);
  pts.emplace_back(0.2, 0.3, 0.4);
  pts.emplace_back(1, 1, 1);  // duplicate
  auto hull = ConvexPolyhedron::from_points(pts);
  ASSERT_TRUE(hull) << hull.error().what();
  EXPECT_EQ(hull->vertex_count(), 8u);
  EXPECT_NEAR(hull->volume(), 1.0, 1e-12);
}

TEST(Convex, Transformed) {
  auto box = *make_box({1, 1, 1});
  Pose p = Pose::Identity();
  p.translate(Eigen::Vector3d(10, 0, 0));
  p.rotate(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  auto moved = box.transformed(p);
  ASSERT_TRUE(moved);
  EXPECT_NEAR(moved->volume(), 8.0, 1e-9);
  EXPECT_TRUE(moved->contains({10 + std::sqrt(2.0) - 1e-6, 0, 0}));
  EXPECT_FALSE(moved->contains({10 + std::sqrt(2.0) + 1e-6, 0, 0}));
  EXPECT_NEAR(moved->aabb().max().x(), 10 + std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(box.aabb(p).max().x(), 10 + std::sqrt(2.0), 1e-9);
}

TEST(Convex, CylinderVolume) {
  auto cyl = make_cylinder(0.1, 0.2, 64);
  ASSERT_TRUE(cyl);
  const double polygon_area = 0.5 * 64 * 0.01 * std::sin(2 * M_PI / 64);
  EXPECT_NEAR(cyl->volume(), polygon_area * 0.4, 1e-12);
}

TEST(Convex, InflatedContainsMinkowskiSum) {
  auto box = *make_box({1, 1, 1});
  auto fat = box.inflated(0.1);
  ASSERT_TRUE(fat) << fat.error().what();
  EXPECT_NEAR(fat->volume(), 2.2 * 2.2 * 2.2, 1e-9);
  EXPECT_TRUE(fat->contains({1.09, 1.09, 1.09}));
}

TEST(Convex, FromPlanes) {
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[a] = 1;
    planes.push_back({n, 2.0});
    planes.push_back({-n, 1.0});
  }
  auto p = ConvexPolyhedron::from_planes(planes, Eigen::Vector3d(0.5, 0.5, 0.5));
  ASSERT_TRUE(p) << p.error().what();
  EXPECT_NEAR(p->volume(), 27.0, 1e-9);
  planes.pop_back();  // unbounded now
  auto q = ConvexPolyhedron::from_planes(planes, Eigen::Vector3d(0.5, 0.5, 0.5));
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error().code, ErrorCode::kDegenerate);
}

TEST(Convex, ReducedSphere) {
  auto sphere = make_sphere_hull(1.0, 200);
  ASSERT_TRUE(sphere);
  EXPECT_EQ(sphere->vertex_count(), 200u);
  double err = -1;
  auto small = sphere->reduced(32, &err);
  ASSERT_TRUE(small) << small.error().what();
  EXPECT_LE(small->vertex_count(), 32u);
  EXPECT_GT(err, 0.0);
  EXPECT_LT(err, 0.25);
  EXPECT_LE(small->volume(), sphere->volume());
  EXPECT_GT(small->volume(), 0.7 * sphere->volume());
  for (const auto& v : small->vertices()) EXPECT_TRUE(sphere->contains(v, 1e-9));
}

// --- bad input ---

TEST(ConvexErrors, CoplanarPointsAreDegenerate) {
  std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}};
  auto hull = ConvexPolyhedron::from_points(pts);
  ASSERT_FALSE(hull);
  EXPECT_EQ(hull.error().code, ErrorCode::kDegenerate) << hull.error().what();
}

TEST(ConvexErrors, CollinearAndCoincident) {
  std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_EQ(ConvexPolyhedron::from_points(line).error().code, ErrorCode::kDegenerate);
  std::vector<Eigen::Vector3d> same(10, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(ConvexPolyhedron::from_points(same).error().code, ErrorCode::kDegenerate);
}

TEST(ConvexErrors, NearlyFlatIsDegenerate) {
  std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-9}};
  auto hull = ConvexPolyhedron::from_points(pts);
  ASSERT_FALSE(hull);
  EXPECT_EQ(hull.error().code, ErrorCode::kDegenerate);
}

TEST(ConvexErrors, TooFewAndNonFinite) {
  std::vector<Eigen::Vector3d> three{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(ConvexPolyhedron::from_points(three).error().code, ErrorCode::kTooFewPoints);
  std::vector<Eigen::Vector3d> nan{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}};
  EXPECT_EQ(ConvexPolyhedron::from_points(nan).error().code, ErrorCode::kNonFinite);
  EXPECT_EQ(make_box({1, -1, 1}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(make_cylinder(1, 1, 2).error().code, ErrorCode::kInvalidArgument);
  auto box = *make_box({1, 1, 1});
  EXPECT_EQ(box.inflated(-1).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(box.reduced(3).error().code, ErrorCode::kInvalidArgument);
}

TEST(PoseErrors, Quaternions) {
  EXPECT_TRUE(make_pose({0, 0, 0}, Eigen::Quaterniond::Identity()));
  auto bad = make_pose({0, 0, 0}, Eigen::Quaterniond(1, 1, 0, 0));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kNonUnitQuaternion);
  EXPECT_NE(bad.error().what().find("norm"), std::string::npos);
  auto nan = make_pose({0, 0, 0}, Eigen::Quaterniond(std::nan(""), 0, 0, 0));
  EXPECT_EQ(nan.error().code, ErrorCode::kNonFinite);
  auto nant = make_pose({0, std::nan(""), 0}, Eigen::Quaterniond::Identity());
  EXPECT_EQ(nant.error().code, ErrorCode::kNonFinite);
  Pose scaled = Pose::Identity();
  scaled.linear() *= 2.0;
  EXPECT_EQ(validate_pose(scaled).error().code, ErrorCode::kInvalidPose);
  Pose mirror = Pose::Identity();
  mirror.linear()(0, 0) = -1;
  EXPECT_EQ(validate_pose(mirror).error().code, ErrorCode::kInvalidPose);
  auto box = *make_box({1, 1, 1});
  EXPECT_FALSE(box.transformed(scaled));
  ConvexSet set({box});
  EXPECT_FALSE(set.set_pose(scaled));
  EXPECT_TRUE(set.pose().isApprox(Pose::Identity()));
}

}  // namespace
}  // namespace kvp::geometry
