#include "geometry/motion/swept_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/shapes.h"
#include "test_models.h"

namespace kvp::geometry {
namespace {

class SweptCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    geometry_ = std::make_unique<RobotGeometry>(*RobotGeometry::create(model_));
    home_ = model_.home_configuration();
  }
  Eigen::VectorXd pan(double angle) const {
    Eigen::VectorXd q = home_;
    q[0] = angle;
    return q;
  }
  // A 2 mm plate standing radially at pan angle `angle`, 0.4-0.7 m from the pan axis, at the
  // height of the stretched-out arm.
  void add_plate(double angle) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.09 + 0.55 * std::cos(angle), 0.55 * std::sin(angle), 0.41);
    ASSERT_TRUE(scene_.add("plate", *ConvexSet::create({*make_box({0.15, 0.001, 0.1})}, X)));
  }
  RobotModel model_ = testing::katana();
  std::unique_ptr<RobotGeometry> geometry_;
  Eigen::VectorXd home_;
  Scene scene_;
};

TEST_F(SweptCheck, RejectsAThinObstacleBetweenSampledPoses) {
  add_plate(0.15);
  RobotCollisionChecker checker(*geometry_, &scene_);
  // Every pose sampled at 0.3 rad steps is free: sampling alone would pass this motion.
  for (double a = -0.6; a <= 0.6 + 1e-9; a += 0.3) ASSERT_TRUE(checker.is_valid(pan(a))) << a;
  auto result = check_swept_path(checker, {pan(-0.6), pan(0.6)});
  ASSERT_TRUE(result.has_value()) << result.error().message;
  EXPECT_FALSE(result->collision_free);
  EXPECT_EQ(result->object, "plate");
  EXPECT_TRUE(result->body.starts_with("katana_")) << result->body;
  EXPECT_TRUE(result->volume.inflated);
  EXPECT_FALSE(result->certified);  // the certificate could not prove it, the hulls decided
}

TEST_F(SweptCheck, CertificateAgreesWithTheHullsNearAnObstacle) {
  // Plates at increasing angles beyond the motion's end (0.6 rad): the nearer ones need
  // bisection; whatever the certificate proves free, the hulls find free too.
  for (double angle : {0.75, 0.9, 1.2}) {
    scene_ = Scene();
    add_plate(angle);
    RobotCollisionChecker checker(*geometry_, &scene_);
    const std::vector<Eigen::VectorXd> path{pan(-0.6), pan(0.0), pan(0.6)};
    auto quick = check_swept_path(checker, path);
    SweptCheckOptions hulls;
    hulls.certify = false;
    auto full = check_swept_path(checker, path, hulls);
    ASSERT_TRUE(quick.has_value() && full.has_value());
    EXPECT_EQ(quick->collision_free, full->collision_free) << angle;
    EXPECT_TRUE(full->collision_free) << angle;
    EXPECT_TRUE(quick->certified) << angle;
  }
}

TEST_F(SweptCheck, FreeMotionPassesAndTheVolumeCoversEverySample) {
  add_plate(1.2);  // far from the motion
  RobotCollisionChecker checker(*geometry_, &scene_);
  const std::vector<Eigen::VectorXd> path{pan(-0.6), pan(0.6)};
  // The clearance certificate proves this motion free without building hulls.
  auto quick = check_swept_path(checker, path);
  ASSERT_TRUE(quick.has_value()) << quick.error().message;
  EXPECT_TRUE(quick->collision_free);
  EXPECT_TRUE(quick->certified);
  EXPECT_GT(quick->distance_queries, 0u);
  EXPECT_TRUE(quick->volume.set.empty());
  SweptCheckOptions hulls;
  hulls.certify = false;
  auto result = check_swept_path(checker, path, hulls);
  ASSERT_TRUE(result.has_value()) << result.error().message;
  EXPECT_TRUE(result->collision_free) << result->body << " " << result->object;
  // The base does not move, so only links beyond the pan joint are swept.
  for (const std::string& body : result->piece_body) EXPECT_NE(body, "base_link");
  // Every vertex of the moving links at intermediate poses lies inside the swept volume.
  std::vector<ConvexSet> placed;
  for (int k = 0; k <= 20; ++k) {
    geometry_->place(Pose::Identity(), pan(-0.6 + 1.2 * k / 20.0), placed);
    const int wrist = *model_.find_link("katana_motor4_lift_link");
    for (const auto& piece : placed[wrist].pieces()) {
      for (const auto& v : piece.vertices()) {
        const Eigen::Vector3d w = placed[wrist].pose() * v;
        bool covered = false;
        for (const auto& swept : result->volume.set.pieces()) covered |= swept.contains(w, 1e-9);
        EXPECT_TRUE(covered) << "k = " << k;
      }
    }
  }
}

TEST_F(SweptCheck, HeldObjectAndTrajectory) {
  add_plate(0.15);
  RobotCollisionChecker checker(*geometry_, &scene_);
  auto traj = time_parameterize(model_, {pan(-0.6), pan(0.6)});
  ASSERT_TRUE(traj.has_value());
  auto arm_only = check_swept_trajectory(checker, *traj);
  ASSERT_TRUE(arm_only.has_value());
  EXPECT_FALSE(arm_only->collision_free);
  // Moving the plate out of the arm's reach but into that of a long held rod: only the rod hits.
  scene_.remove("plate");
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.09 + 0.9 * std::cos(0.15), 0.9 * std::sin(0.15), 0.41);
  ASSERT_TRUE(scene_.add("plate", *ConvexSet::create({*make_box({0.05, 0.001, 0.1})}, X)));
  auto free = check_swept_trajectory(checker, *traj);
  ASSERT_TRUE(free.has_value());
  EXPECT_TRUE(free->collision_free);
  ASSERT_TRUE(checker.attach(
      {"rod",
       "katana_gripper_tool_frame",
       *ConvexSet::create({*make_box({0.01, 0.01, 0.15})}, make_translation(0, 0, 0.1)),
       {"katana_r_finger_link", "katana_l_finger_link"}}));
  auto held = check_swept_trajectory(checker, *traj);
  ASSERT_TRUE(held.has_value());
  EXPECT_FALSE(held->collision_free);
  EXPECT_EQ(held->body, "rod");
}

TEST_F(SweptCheck, BadPathIsAnError) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  EXPECT_FALSE(check_swept_path(checker, {}).has_value());
  EXPECT_FALSE(check_swept_path(checker, {pan(0), pan(9.0)}).has_value());
  auto single = check_swept_path(checker, {pan(0)});
  ASSERT_TRUE(single.has_value());
  EXPECT_TRUE(single->collision_free);
}

}  // namespace
}  // namespace kvp::geometry
