#include "geometry/motion/arm_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/shapes.h"
#include "test_models.h"

namespace kvp::geometry {
namespace {

class ArmMotionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { quiet_ompl_logging(); }
  void SetUp() override {
    geometry_ = std::make_unique<RobotGeometry>(*RobotGeometry::create(model_));
    chain_ = std::make_unique<KinematicChain>(*KinematicChain::create(model_, "arm"));
    // A 2 mm radial plate at pan angle 0.15, 0.4-0.7 m from the pan axis, at arm height.
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.09 + 0.55 * std::cos(0.15), 0.55 * std::sin(0.15), 0.41);
    ASSERT_TRUE(scene_.add("plate", *ConvexSet::create({*make_box({0.15, 0.001, 0.1})}, X)));
  }
  Eigen::VectorXd pan(double angle) const {
    Eigen::VectorXd q = model_.home_configuration();
    q[0] = angle;
    return q;
  }
  RobotModel model_ = testing::katana();
  std::unique_ptr<RobotGeometry> geometry_;
  std::unique_ptr<KinematicChain> chain_;
  Scene scene_;
};

TEST_F(ArmMotionTest, CoarseChecksThatMissThePlateAreCaughtBySweeping) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  ArmMotionOptions options;
  options.plan.max_check_step = 10.0;  // only the ends of each motion are checked
  options.max_attempts = 1;
  auto motion = plan_arm_motion(*chain_, checker, pan(-0.6), pan(0.6), options);
  ASSERT_TRUE(motion.has_value()) << motion.error().message;
  EXPECT_EQ(motion->status, PlanStatus::kSweptVolumeCollision) << to_string(motion->status);
  EXPECT_EQ(motion->swept_object, "plate");
}

TEST_F(ArmMotionTest, SolvedMotionsPassTheSweptCheck) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  ArmMotionOptions options;
  options.plan.max_check_step = 0.3;
  options.plan.time_limit = 2.0;
  options.max_attempts = 6;
  auto motion = plan_arm_motion(*chain_, checker, pan(-0.6), pan(0.6), options);
  ASSERT_TRUE(motion.has_value()) << motion.error().message;
  ASSERT_EQ(motion->status, PlanStatus::kSolved) << to_string(motion->status);
  EXPECT_TRUE(motion->swept_checked);
  // Checked again independently, with a tighter tolerance.
  SweptCheckOptions tight;
  tight.tolerance = 0.002;
  auto again = check_swept_path(checker, motion->plan.path, tight);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(again->collision_free) << again->body << " " << again->object;
  // The trajectory starts and ends at rest at the requested configurations.
  EXPECT_GT(motion->trajectory.duration(), 0.0);
  const auto samples = motion->trajectory.sample_at_rate(50.0);
  EXPECT_EQ(samples.front().q, pan(-0.6));
  EXPECT_LT((samples.back().q - pan(0.6)).norm(), 1e-12);
  EXPECT_LT(samples.back().qd.norm(), 1e-12);
}

TEST_F(ArmMotionTest, BadOptionsAreErrors) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  ArmMotionOptions options;
  options.max_attempts = 0;
  EXPECT_FALSE(plan_arm_motion(*chain_, checker, pan(-0.6), pan(0.6), options).has_value());
}

}  // namespace
}  // namespace kvp::geometry
