#include "geometry/motion/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_models.h"

namespace kvp::geometry {
namespace {

std::vector<Eigen::VectorXd> three_waypoints() {
  return {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.2), Eigen::Vector2d(1.0, 1.2)};
}

TEST(Trajectory, RespectsLimitsAndPassesThroughWaypoints) {
  const Eigen::Vector2d v(0.5, 1.0);
  const Eigen::Vector2d a(1.0, 2.0);
  auto traj = time_parameterize(three_waypoints(), v, a);
  ASSERT_TRUE(traj.has_value()) << traj.error().message;
  const auto times = traj->waypoint_times();
  ASSERT_EQ(times.size(), 3u);
  for (size_t i = 0; i < times.size(); ++i) {
    const TrajectorySample s = traj->sample(times[i]);
    EXPECT_TRUE(s.q.isApprox(three_waypoints()[i], 1e-12) ||
                (s.q - three_waypoints()[i]).norm() < 1e-12);
    EXPECT_LT(s.qd.norm(), 1e-9) << "stops at waypoint " << i;
  }
  const auto samples = traj->sample_at_rate(1000.0);
  for (size_t k = 0; k < samples.size(); ++k) {
    EXPECT_LE(samples[k].qd.cwiseAbs().cwiseQuotient(v).maxCoeff(), 1.0 + 1e-9);
    EXPECT_LE(samples[k].qdd.cwiseAbs().cwiseQuotient(a).maxCoeff(), 1.0 + 1e-9);
    if (k > 0) {
      // Positions integrate the velocities (trapezoid rule, 1 ms steps).
      const double dt = samples[k].t - samples[k - 1].t;
      const Eigen::VectorXd predicted =
          samples[k - 1].q + 0.5 * dt * (samples[k - 1].qd + samples[k].qd);
      EXPECT_LT((predicted - samples[k].q).norm(), 1e-5) << "t = " << samples[k].t;
    }
  }
  EXPECT_DOUBLE_EQ(samples.back().t, traj->duration());
}

TEST(Trajectory, SegmentsAreStraightLinesWithSynchronisedJoints) {
  auto traj =
      time_parameterize(three_waypoints(), Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.0, 2.0));
  ASSERT_TRUE(traj.has_value());
  const double t1 = traj->waypoint_times()[1];
  for (double t = 0.0; t < t1; t += t1 / 37) {
    const Eigen::VectorXd q = traj->sample(t).q;
    EXPECT_NEAR(q[1], 0.2 * q[0], 1e-12);  // on the segment (0,0)-(1,0.2)
  }
}

TEST(Trajectory, DurationMatchesTheTrapezoidOfTheLimitingJoint) {
  // One joint moving 2 rad with v = 1 rad/s, a = 2 rad/s^2: ramps of 0.5 s covering 0.25 rad
  // each, 1.5 rad of cruise at 1 rad/s: 2.5 s in all.
  auto long_move =
      time_parameterize({Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 2.0)},
                        Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 2.0));
  ASSERT_TRUE(long_move.has_value());
  EXPECT_NEAR(long_move->duration(), 2.5, 1e-12);
  // 0.2 rad never reaches 1 rad/s: a triangle, 0.1 rad = 0.5 * 2 * t^2 per ramp.
  auto short_move =
      time_parameterize({Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 0.2)},
                        Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 2.0));
  ASSERT_TRUE(short_move.has_value());
  EXPECT_NEAR(short_move->duration(), 2.0 * std::sqrt(0.1), 1e-12);
  // Halving the velocity scale slows the cruise.
  TimingOptions slow;
  slow.velocity_scale = 0.5;
  auto slower =
      time_parameterize({Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 2.0)},
                        Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 2.0), slow);
  ASSERT_TRUE(slower.has_value());
  EXPECT_GT(slower->duration(), long_move->duration() + 1.0);
}

TEST(Trajectory, BadInputIsAnError) {
  EXPECT_FALSE(time_parameterize({}, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)).has_value());
  EXPECT_FALSE(time_parameterize(three_waypoints(), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1))
                   .has_value());
  EXPECT_FALSE(time_parameterize(three_waypoints(), Eigen::Vector3d(1, 1, 1), Eigen::Vector2d(1, 1))
                   .has_value());
  TimingOptions bad;
  bad.velocity_scale = 1.5;
  EXPECT_FALSE(
      time_parameterize(three_waypoints(), Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1), bad)
          .has_value());
  // A single waypoint is a trajectory of zero length.
  auto still =
      time_parameterize({Eigen::Vector2d(0.3, 0.4)}, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1));
  ASSERT_TRUE(still.has_value());
  EXPECT_EQ(still->duration(), 0.0);
  EXPECT_EQ(still->sample_at_rate(100.0).size(), 1u);
}

TEST(Trajectory, ModelLimitsAndMissingAccelerationLimit) {
  const RobotModel model = testing::katana();
  Eigen::VectorXd q0 = model.home_configuration();
  Eigen::VectorXd q1 = q0;
  q1[0] = 1.0;
  auto traj = time_parameterize(model, {q0, q1});
  ASSERT_TRUE(traj.has_value()) << traj.error().message;
  // Pan: v = 2.208932 rad/s, a = 2 rad/s^2 over 1 rad: v^2/a = 2.44 > 1, so a triangle.
  EXPECT_NEAR(traj->duration(), 2.0 * std::sqrt(1.0 / 2.0), 1e-9);

  auto no_acc = parse_robot_model(R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)",
                                  ".");
  ASSERT_TRUE(no_acc.has_value());
  auto missing = time_parameterize(*no_acc, {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)});
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("'j'"), std::string::npos);
  // Outside the limits: rejected naming the joint.
  q1[0] = 5.0;
  auto outside = time_parameterize(model, {q0, q1});
  ASSERT_FALSE(outside.has_value());
  EXPECT_NE(outside.error().message.find("katana_motor1_pan_joint"), std::string::npos);
}

}  // namespace
}  // namespace kvp::geometry
