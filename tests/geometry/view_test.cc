#include <gtest/gtest.h>

#include <cmath>

#include "geometry/shapes.h"
#include "geometry/view.h"

namespace kvp::geometry {
namespace {

ConvexSet box_at(double hx, double hy, double hz, double x, double y, double z) {
  return *ConvexSet::create({*make_box({hx, hy, hz})}, make_translation(x, y, z));
}

TEST(View, FrustumShape) {
  CameraModel cam{.fov_y = M_PI / 2, .aspect = 2.0, .near_distance = 1.0, .far_distance = 3.0};
  auto f = make_frustum(cam);
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_EQ(f->vertex_count(), 8u);
  EXPECT_EQ(f->planes().size(), 6u);
  // A frustum of a pyramid: V = h/3 (A1 + A2 + sqrt(A1 A2)), A = (2 z tan)(2 z tan aspect).
  const double a1 = 2 * 1 * 2 * 2, a2 = 2 * 3 * 2 * 6;
  EXPECT_NEAR(f->volume(), 2.0 / 3.0 * (a1 + a2 + std::sqrt(a1 * a2)), 1e-9);
  EXPECT_TRUE(f->contains({0, 0, 2}));
  EXPECT_TRUE(f->contains({3.9, 1.9, 2}));  // half widths at z=2: 4 (x), 2 (y)
  EXPECT_FALSE(f->contains({4.1, 0, 2}));
  EXPECT_FALSE(f->contains({0, 0, 0.5}));  // before the near plane
  EXPECT_FALSE(f->contains({0, 0, -2}));   // behind the camera
}

TEST(View, InsideOccludedAndVisible) {
  // Camera at the origin looking along +x (optical z -> world x).
  Pose cam_pose = Pose::Identity();
  cam_pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // columns: x_c = -y_w, y_c = -z_w, z_c = x_w
  CameraModel cam{.fov_y = 0.8, .aspect = 1.0, .near_distance = 0.1, .far_distance = 4.0};
  Scene scene;
  ASSERT_TRUE(scene.add("cup", box_at(0.05, 0.05, 0.05, 2.0, 0, 0), Role::kMovable));
  ASSERT_TRUE(scene.add("table", box_at(1, 1, 0.05, 2.0, 0, -0.1)));  // touches the cup from below
  auto v = visibility(scene, "cup", cam, cam_pose);
  ASSERT_TRUE(v) << v.error().what();
  EXPECT_TRUE(v->inside_cone);
  EXPECT_TRUE(v->visible) << "fraction " << v->visible_fraction;
  EXPECT_TRUE(v->occluders.empty());
  EXPECT_EQ(v->samples, 8u + 6u);

  // A wall between camera and cup occludes it.
  ASSERT_TRUE(scene.add("wall", box_at(0.01, 0.5, 0.5, 1.0, 0, 0)));
  v = visibility(scene, "cup", cam, cam_pose);
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->inside_cone);
  EXPECT_FALSE(v->visible);
  EXPECT_EQ(v->visible_fraction, 0.0);
  EXPECT_EQ(v->occluders, std::vector<std::string>{"wall"});
  VisibilityOptions ignore_wall;
  ignore_wall.exclude = {"wall"};
  EXPECT_TRUE(visibility(scene, "cup", cam, cam_pose, ignore_wall)->visible);

  // A narrow post hides part of the cup: partly visible.
  ASSERT_TRUE(scene.remove("wall"));
  ASSERT_TRUE(scene.add("post", box_at(0.01, 0.02, 0.5, 1.0, 0.02, 0)));
  v = visibility(scene, "cup", cam, cam_pose);
  ASSERT_TRUE(v);
  EXPECT_GT(v->visible_fraction, 0.0);
  EXPECT_LT(v->visible_fraction, 1.0);
  EXPECT_FALSE(v->visible);
  VisibilityOptions half;
  half.min_visible_fraction = 0.3;
  EXPECT_TRUE(visibility(scene, "cup", cam, cam_pose, half)->visible);

  // Outside the cone: behind the camera, or beyond the far plane.
  EXPECT_FALSE(visibility(scene, box_at(0.05, 0.05, 0.05, -2, 0, 0), cam, cam_pose)->inside_cone);
  EXPECT_FALSE(visibility(scene, box_at(0.05, 0.05, 0.05, 5, 0, 0), cam, cam_pose)->visible);
  // Partly outside the cone is not inside.
  EXPECT_FALSE(visibility(scene, box_at(0.05, 0.5, 0.05, 1, 0, 0), cam, cam_pose)->inside_cone);
}

TEST(ViewErrors, BadInput) {
  Scene scene;
  CameraModel bad{.fov_y = 0, .aspect = 1, .near_distance = 0.1, .far_distance = 1};
  EXPECT_EQ(make_frustum(bad).error().code, ErrorCode::kInvalidArgument);
  bad = {.fov_y = 1, .aspect = 1, .near_distance = 1, .far_distance = 0.5};
  EXPECT_EQ(make_frustum(bad).error().code, ErrorCode::kInvalidArgument);
  bad = {.fov_y = std::nan(""), .aspect = 1, .near_distance = 0.1, .far_distance = 1};
  EXPECT_EQ(make_frustum(bad).error().code, ErrorCode::kNonFinite);
  EXPECT_EQ(visibility(scene, "ghost", CameraModel{}, Pose::Identity()).error().code,
            ErrorCode::kNotFound);
  Pose scaled = Pose::Identity();
  scaled.linear() *= 3;
  EXPECT_EQ(make_view_cone(CameraModel{}, scaled).error().code, ErrorCode::kInvalidPose);
}

}  // namespace
}  // namespace kvp::geometry
