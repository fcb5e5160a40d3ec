#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/motion/kinematics.h"
#include "test_models.h"

namespace kvp::geometry {
namespace {

Eigen::VectorXd random_configuration(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.dof());
  const Eigen::VectorXd lo = model.lower_limits();
  const Eigen::VectorXd hi = model.upper_limits();
  for (int i = 0; i < model.dof(); ++i) {
    q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  }
  return q;
}

TEST(Kinematics, PlanarTwoLinkArmMatchesClosedForm) {
  auto model = parse_robot_model(R"(<robot name="planar">
    <link name="b"/><link name="l1"/><link name="l2"/><link name="tip"/>
    <joint name="j1" type="revolute"><parent link="b"/><child link="l1"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
    <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
      <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
    <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
  </robot>)",
                                 ".");
  ASSERT_TRUE(model.has_value()) << model.error().message;
  auto chain = KinematicChain::create(*model, "b", "tip");
  ASSERT_TRUE(chain.has_value()) << chain.error().message;
  EXPECT_EQ(chain->dof(), 2);
  for (double a : {-1.0, 0.0, 0.4}) {
    for (double b : {-2.0, 0.3, 1.5}) {
      const Eigen::VectorXd q = Eigen::Vector2d(a, b);
      const Pose X = chain->tip_pose(q);
      EXPECT_NEAR(X.translation().x(), 0.5 * std::cos(a) + 0.3 * std::cos(a + b), 1e-12);
      EXPECT_NEAR(X.translation().y(), 0.5 * std::sin(a) + 0.3 * std::sin(a + b), 1e-12);
      EXPECT_NEAR(X.translation().z(), 0.0, 1e-12);
    }
  }
}

void expect_jacobian_matches_finite_differences(const RobotModel& model, const char* chain_name) {
  auto chain = KinematicChain::create(model, chain_name);
  ASSERT_TRUE(chain.has_value()) << chain.error().message;
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_configuration(model, rng);
    const Eigen::MatrixXd J = chain->jacobian(q);
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), chain->dof());
    const Pose X0 = chain->tip_pose(q);
    const double h = 1e-6;
    for (int c = 0; c < chain->dof(); ++c) {
      Eigen::VectorXd qh = q;
      qh[chain->q_indices()[c]] += h;
      const Pose X1 = chain->tip_pose(qh);
      const Eigen::Vector3d v = (X1.translation() - X0.translation()) / h;
      const Eigen::AngleAxisd dR(X1.linear() * X0.linear().transpose());
      const Eigen::Vector3d w = dR.axis() * dR.angle() / h;
      EXPECT_LT((J.block<3, 1>(0, c) - w).norm(), 1e-5) << chain_name << " column " << c;
      EXPECT_LT((J.block<3, 1>(3, c) - v).norm(), 1e-5) << chain_name << " column " << c;
    }
  }
}

TEST(Kinematics, JacobianMatchesFiniteDifferencesKatana) {
  expect_jacobian_matches_finite_differences(testing::katana(), "arm");
}

TEST(Kinematics, JacobianMatchesFiniteDifferencesLwr) {
  expect_jacobian_matches_finite_differences(testing::lwr(), "arm");
}

TEST(Kinematics, ChainTipAgreesWithTreeForwardKinematics) {
  const RobotModel model = testing::lwr();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  EXPECT_EQ(chain->dof(), 7);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_configuration(model, rng);
    const auto poses = forward_kinematics(model, q);
    EXPECT_TRUE(poses[chain->tip_link()].isApprox(chain->tip_pose(q), 1e-12));
  }
}

TEST(Kinematics, KatanaStretchedOutReachesTheSumOfItsLinks) {
  // At zero every Katana joint frame is parallel to the base: the tool sits at the sum of the
  // link lengths along x, above the shoulder height, approaching along +x.
  const RobotModel model = testing::katana();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  EXPECT_EQ(chain->dof(), 5);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
  const auto poses = forward_kinematics(model, q);
  const Pose X_BA = poses[chain->base_link()];
  const Pose X_AT = X_BA.inverse() * chain->tip_pose(q);
  EXPECT_TRUE(X_AT.translation().isApprox(
      Eigen::Vector3d(0.19 + 0.139 + 0.1473 + 0.1505, 0, 0.2015), 1e-9));
  EXPECT_TRUE((X_AT.linear().col(2)).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
}

TEST(Kinematics, ChainErrors) {
  const RobotModel model = testing::katana();
  EXPECT_FALSE(KinematicChain::create(model, "nochain").has_value());
  auto reversed = KinematicChain::create(model, "katana_gripper_tool_frame", "base_link");
  ASSERT_FALSE(reversed.has_value());
  EXPECT_NE(reversed.error().message.find("ancestor"), std::string::npos);
  auto missing = KinematicChain::create(model, "base_link", "katana_hand");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("katana_hand"), std::string::npos);
}

}  // namespace
}  // namespace kvp::geometry
