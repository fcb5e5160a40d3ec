#include "geometry/motion/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "test_models.h"

namespace kvp::geometry {
namespace {

Eigen::VectorXd random_chain_configuration(const KinematicChain& chain, const Eigen::VectorXd& q0,
                                           std::mt19937_64& rng) {
  Eigen::VectorXd q = q0;
  const Eigen::VectorXd lo = chain.lower_limits();
  const Eigen::VectorXd hi = chain.upper_limits();
  Eigen::VectorXd x(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    x[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  }
  chain.insert(x, q);
  return q;
}

struct RoundTrip {
  int solved = 0;
  int trials = 0;
  double worst_position = 0.0;
  double worst_angle = 0.0;
};

RoundTrip round_trip(const RobotModel& model, IkTarget::Kind kind, int trials) {
  auto chain = KinematicChain::create(model, "arm");
  EXPECT_TRUE(chain.has_value());
  std::mt19937_64 rng(2024);
  RoundTrip stats;
  const Eigen::VectorXd home = model.home_configuration();
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q_true = random_chain_configuration(*chain, home, rng);
    const Pose X = chain->tip_pose(q_true);
    const IkTarget target = kind == IkTarget::Kind::kPose
                                ? IkTarget::pose(X)
                                : IkTarget::position_approach(X.translation(), X.linear().col(2));
    auto result = solve_ik(*chain, target, home);
    EXPECT_TRUE(result.has_value());
    ++stats.trials;
    if (result->status != IkStatus::kSolved) continue;
    ++stats.solved;
    // Check the answer independently of the solver's own report.
    const Pose X_found = chain->tip_pose(result->q);
    const double position = (X_found.translation() - X.translation()).norm();
    const double angle =
        kind == IkTarget::Kind::kPose
            ? Eigen::AngleAxisd(X.linear().transpose() * X_found.linear()).angle()
            : std::acos(std::clamp(X_found.linear().col(2).dot(X.linear().col(2)), -1.0, 1.0));
    stats.worst_position = std::max(stats.worst_position, position);
    stats.worst_angle = std::max(stats.worst_angle, angle);
    EXPECT_TRUE(model.check_configuration(result->q).has_value());
    EXPECT_NEAR(result->position_error, position, 1e-9);
  }
  return stats;
}

TEST(InverseKinematics, KatanaPositionApproachRoundTrips) {
  const RoundTrip stats = round_trip(testing::katana(), IkTarget::Kind::kPositionApproach, 100);
  RecordProperty("success_rate", std::to_string(double(stats.solved) / stats.trials));
  EXPECT_GE(stats.solved, 97) << "of " << stats.trials;
  EXPECT_LE(stats.worst_position, IkOptions{}.position_tolerance);
  EXPECT_LE(stats.worst_angle, IkOptions{}.angle_tolerance);
}

TEST(InverseKinematics, LwrFullPoseRoundTrips) {
  const RoundTrip stats = round_trip(testing::lwr(), IkTarget::Kind::kPose, 100);
  RecordProperty("success_rate", std::to_string(double(stats.solved) / stats.trials));
  EXPECT_GE(stats.solved, 97) << "of " << stats.trials;
  EXPECT_LE(stats.worst_position, IkOptions{}.position_tolerance);
  EXPECT_LE(stats.worst_angle, IkOptions{}.angle_tolerance);
}

TEST(InverseKinematics, UnreachablePoseIsAClearFailure) {
  const RobotModel model = testing::katana();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  // 2 m above the floor: the shoulder is 0.41 m up and the arm reaches 0.63 m from it.
  auto result = solve_ik(
      *chain, IkTarget::position_approach(Eigen::Vector3d(0.3, 0.0, 2.0), Eigen::Vector3d::UnitZ()),
      model.home_configuration());
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->status, IkStatus::kUnreachable);
  EXPECT_GT(result->position_error, 2.0 - 0.41 - 0.63 - 1e-3);
  EXPECT_EQ(result->seeds_tried, IkOptions{}.max_seeds);
  EXPECT_TRUE(model.check_configuration(result->q).has_value());
}

TEST(InverseKinematics, SeedOutsideLimitsIsRejectedNamingTheJoint) {
  const RobotModel model = testing::lwr();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  Eigen::VectorXd seed = model.home_configuration();
  seed[*model.find_joint("lwr_joint_4") >= 0 ? model.joint(*model.find_joint("lwr_joint_4")).q_index
                                             : 0] = 3.0;
  auto result = solve_ik(*chain, IkTarget::pose(chain->tip_pose(model.home_configuration())), seed);
  ASSERT_FALSE(result.has_value());
  EXPECT_NE(result.error().message.find("lwr_joint_4"), std::string::npos)
      << result.error().message;
}

TEST(InverseKinematics, NonFiniteTargetIsAnError) {
  const RobotModel model = testing::katana();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  auto result =
      solve_ik(*chain, IkTarget::position_approach({0.3, 0, 0.5}, Eigen::Vector3d::Zero()),
               model.home_configuration());
  EXPECT_FALSE(result.has_value());
}

TEST(InverseKinematics, DeterministicForEqualCalls) {
  const RobotModel model = testing::katana();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  const IkTarget target =
      IkTarget::position_approach(Eigen::Vector3d(0.45, 0.2, 0.3), Eigen::Vector3d(0, 0, -1));
  auto a = solve_ik(*chain, target, model.home_configuration());
  auto b = solve_ik(*chain, target, model.home_configuration());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->q, b->q);
  EXPECT_EQ(a->seeds_tried, b->seeds_tried);
}

// Rejects every configuration whose elbow bends one way, so IK must find the other branch.
class ElbowSign final : public ConfigurationValidity {
 public:
  ElbowSign(int index, double sign) : index_(index), sign_(sign) {}
  bool is_valid(const Eigen::VectorXd& q) const override { return sign_ * q[index_] >= 0.0; }

 private:
  int index_;
  double sign_;
};

TEST(InverseKinematics, ValidityCheckerRejectsSolutions) {
  const RobotModel model = testing::katana();
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(chain.has_value());
  const int elbow = model.joint(*model.find_joint("katana_motor3_lift_joint")).q_index;
  Eigen::VectorXd q_true = model.home_configuration();
  chain->insert((Eigen::VectorXd(5) << 0.3, 0.8, 1.0, 0.5, 0.2).finished(), q_true);
  const Pose X = chain->tip_pose(q_true);
  const IkTarget target = IkTarget::position_approach(X.translation(), X.linear().col(2));
  IkOptions options;
  options.max_seeds = 30;
  const ElbowSign negative_elbow(elbow, -1.0);
  auto other = solve_ik(*chain, target, model.home_configuration(), options, &negative_elbow);
  ASSERT_TRUE(other.has_value());
  if (other->status == IkStatus::kSolved) {
    EXPECT_LE(other->q[elbow], 0.0);
    EXPECT_TRUE(negative_elbow.is_valid(other->q));
  } else {
    EXPECT_EQ(other->status, IkStatus::kInCollision);
  }
  class Never final : public ConfigurationValidity {
   public:
    bool is_valid(const Eigen::VectorXd&) const override { return false; }
  } never;
  auto rejected = solve_ik(*chain, target, q_true, options, &never);
  ASSERT_TRUE(rejected.has_value());
  EXPECT_EQ(rejected->status, IkStatus::kInCollision);
  EXPECT_GT(rejected->collision_rejections, 0);
}

}  // namespace
}  // namespace kvp::geometry
