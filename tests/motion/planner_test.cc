#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "geometry/motion/arm_planner.h"
#include "geometry/motion/base_planner.h"
#include "geometry/motion/inverse_kinematics.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/trajectory.h"
#include "geometry/shapes.h"
#include "test_models.h"

namespace kvp::geometry {
namespace {

ConvexSet box_at(const Eigen::Vector3d& center, const Eigen::Vector3d& half) {
  auto set =
      ConvexSet::create({*make_box(half)}, make_translation(center.x(), center.y(), center.z()));
  EXPECT_TRUE(set.has_value());
  return *set;
}

// Every waypoint valid, and every straight segment valid at steps no longer than `step`.
void expect_path_valid(const std::vector<Eigen::VectorXd>& path,
                       const ConfigurationValidity& validity, double step) {
  ASSERT_GE(path.size(), 2u);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step)));
    for (int k = 0; k <= n; ++k) {
      ASSERT_TRUE(validity.is_valid(path[i] + d * (double(k) / n)))
          << "segment " << i << " step " << k << " of " << n;
    }
  }
}

class ArmPlanning : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { quiet_ompl_logging(); }
  void SetUp() override {
    geometry_ = std::make_unique<RobotGeometry>(*RobotGeometry::create(model_));
    chain_ = std::make_unique<KinematicChain>(*KinematicChain::create(model_, "arm"));
    home_ = model_.home_configuration();
  }
  Eigen::VectorXd arm(double a, double b, double c, double d, double e) const {
    Eigen::VectorXd q = home_;
    chain_->insert((Eigen::VectorXd(5) << a, b, c, d, e).finished(), q);
    return q;
  }
  RobotModel model_ = testing::katana();
  std::unique_ptr<RobotGeometry> geometry_;
  std::unique_ptr<KinematicChain> chain_;
  Eigen::VectorXd home_;
  Scene scene_;
};

TEST_F(ArmPlanning, AroundAWallBetweenStartAndGoal) {
  // Arm stretched forward-left and forward-right, tool about 0.3 m above the floor; a thin wall
  // straight ahead blocks the direct pan, so the path must lift the arm over it.
  ASSERT_TRUE(scene_.add("wall", box_at({0.6, 0.0, 0.35}, {0.3, 0.01, 0.2})));
  ASSERT_TRUE(scene_.add("floor", box_at({0.0, 0.0, -0.05}, {2.0, 2.0, 0.05})));
  RobotCollisionChecker checker(*geometry_, &scene_);
  const Eigen::VectorXd start = arm(0.6, 0.0, -0.3, 0.0, 0.0);
  const Eigen::VectorXd goal = arm(-0.6, 0.0, -0.3, 0.0, 0.0);
  ASSERT_TRUE(checker.is_valid(start));
  ASSERT_TRUE(checker.is_valid(goal));
  // The straight joint-space line collides: the problem is not trivial.
  bool straight_free = true;
  for (int k = 0; k <= 50; ++k)
    straight_free &= checker.is_valid(start + (goal - start) * k / 50.0);
  ASSERT_FALSE(straight_free);

  PlanOptions options;
  options.time_limit = 5.0;
  auto plan = plan_arm_path(*chain_, start, goal, checker, options);
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->status, PlanStatus::kSolved) << to_string(plan->status);
  EXPECT_EQ(plan->path.front(), start);
  EXPECT_EQ(plan->path.back(), goal);
  EXPECT_GT(plan->validity_checks, 10u);
  expect_path_valid(plan->path, checker, options.max_check_step);
}

TEST_F(ArmPlanning, EqualSeedsGiveEqualPathsWhateverRanBefore) {
  // OMPL's process-wide seed sequence advances with every planner; the per-call seed does not.
  ASSERT_TRUE(scene_.add("wall", box_at({0.6, 0.0, 0.35}, {0.3, 0.01, 0.2})));
  ASSERT_TRUE(scene_.add("floor", box_at({0.0, 0.0, -0.05}, {2.0, 2.0, 0.05})));
  RobotCollisionChecker checker(*geometry_, &scene_);
  const Eigen::VectorXd start = arm(0.6, 0.0, -0.3, 0.0, 0.0);
  const Eigen::VectorXd goal = arm(-0.6, 0.0, -0.3, 0.0, 0.0);
  PlanOptions options;
  options.time_limit = 5.0;
  options.simplify = false;  // the shortcut has its own time budget
  auto first = plan_arm_path(*chain_, start, goal, checker, options);
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->status, PlanStatus::kSolved);
  options.seed = 2;
  auto other = plan_arm_path(*chain_, start, goal, checker, options);
  ASSERT_TRUE(other.has_value());
  options.seed = 1;
  auto again = plan_arm_path(*chain_, start, goal, checker, options);
  ASSERT_TRUE(again.has_value());
  ASSERT_EQ(again->status, PlanStatus::kSolved);
  ASSERT_EQ(again->path.size(), first->path.size());
  for (size_t i = 0; i < first->path.size(); ++i) EXPECT_EQ(again->path[i], first->path[i]);
  EXPECT_EQ(again->validity_checks, first->validity_checks);
  // A different seed explores differently (the paths are not the same waypoints).
  ASSERT_EQ(other->status, PlanStatus::kSolved);
  EXPECT_FALSE(other->path.size() == first->path.size() &&
               std::equal(other->path.begin(), other->path.end(), first->path.begin()));
}

TEST_F(ArmPlanning, DirectMotionSkipsThePlanner) {
  ASSERT_TRUE(scene_.add("floor", box_at({0.0, 0.0, -0.05}, {2.0, 2.0, 0.05})));
  RobotCollisionChecker checker(*geometry_, &scene_);
  const Eigen::VectorXd start = arm(0.6, 0.5, -0.3, 0.0, 0.0);
  const Eigen::VectorXd goal = arm(-0.6, 0.5, -0.3, 0.0, 0.0);
  PlanOptions options;
  options.try_direct = true;
  auto plan = plan_arm_path(*chain_, start, goal, checker, options);
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->status, PlanStatus::kSolved);
  ASSERT_EQ(plan->path.size(), 2u);
  expect_path_valid(plan->path, checker, options.max_check_step);
  // With a wall in between the straight motion is invalid and the planner goes around.
  ASSERT_TRUE(scene_.add("wall", box_at({0.6, 0.0, 0.35}, {0.3, 0.01, 0.2})));
  auto around = plan_arm_path(*chain_, arm(0.6, 0.0, -0.3, 0.0, 0.0),
                              arm(-0.6, 0.0, -0.3, 0.0, 0.0), checker, options);
  ASSERT_TRUE(around.has_value());
  ASSERT_EQ(around->status, PlanStatus::kSolved);
  EXPECT_GT(around->path.size(), 2u);
  expect_path_valid(around->path, checker, options.max_check_step);
}

TEST_F(ArmPlanning, OtherPlannersAreSelectable) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  for (PlannerType type : {PlannerType::kRRT, PlannerType::kBKPIECE1, PlannerType::kPRM}) {
    PlanOptions options;
    options.planner = type;
    options.time_limit = 2.0;
    auto plan = plan_arm_path(*chain_, arm(0.5, 0.3, 0.9, 0.4, 0.0), arm(-0.5, 0.6, 0.5, 0.2, 1.0),
                              checker, options);
    ASSERT_TRUE(plan.has_value());
    EXPECT_EQ(plan->status, PlanStatus::kSolved) << to_string(type);
    if (plan->status == PlanStatus::kSolved) expect_path_valid(plan->path, checker, 0.02);
  }
}

// Valid only with the pan joint away from zero: start and goal lie in two disconnected parts
// of the configuration space, so no path exists.
class SplitPan final : public ConfigurationValidity {
 public:
  bool is_valid(const Eigen::VectorXd& q) const override { return std::abs(q[0]) > 0.5; }
};

TEST_F(ArmPlanning, NoSolutionIsATimeoutStatus) {
  const SplitPan split;
  PlanOptions options;
  options.time_limit = 0.2;
  auto plan = plan_arm_path(*chain_, arm(-1.0, 0.3, 0.9, 0.4, 0), arm(1.0, 0.3, 0.9, 0.4, 0), split,
                            options);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->status, PlanStatus::kTimeout);
  EXPECT_TRUE(plan->path.empty());
}

TEST_F(ArmPlanning, InvalidStartAndGoalAreStatuses) {
  const SplitPan split;
  auto bad_start =
      plan_arm_path(*chain_, arm(0.0, 0.3, 0.9, 0.4, 0), arm(1.0, 0.3, 0.9, 0.4, 0), split);
  ASSERT_TRUE(bad_start.has_value());
  EXPECT_EQ(bad_start->status, PlanStatus::kInvalidStart);
  auto bad_goal =
      plan_arm_path(*chain_, arm(1.0, 0.3, 0.9, 0.4, 0), arm(0.1, 0.3, 0.9, 0.4, 0), split);
  ASSERT_TRUE(bad_goal.has_value());
  EXPECT_EQ(bad_goal->status, PlanStatus::kInvalidGoal);
}

TEST_F(ArmPlanning, OutOfLimitsIsAnErrorNamingTheJoint) {
  const AlwaysValid free;
  auto plan = plan_arm_path(*chain_, home_, arm(0, 3.0, 0, 0, 0), free);
  ASSERT_FALSE(plan.has_value());
  EXPECT_NE(plan.error().message.find("katana_motor2_lift_joint"), std::string::npos)
      << plan.error().message;
}

TEST_F(ArmPlanning, CancelFlagStopsPlanning) {
  const SplitPan split;
  std::atomic<bool> cancel{false};
  PlanOptions options;
  options.time_limit = 30.0;
  options.cancel = &cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cancel = true;
  });
  auto plan = plan_arm_path(*chain_, arm(-1.0, 0.3, 0.9, 0.4, 0), arm(1.0, 0.3, 0.9, 0.4, 0), split,
                            options);
  canceller.join();
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->status, PlanStatus::kCancelled);
  EXPECT_LT(plan->planning_time, 10.0);  // far below the 30 s limit: the flag stopped it
}

TEST_F(ArmPlanning, HeldObjectIsCheckedAlongThePath) {
  // A long rod in the gripper: the plan with the rod must keep the rod clear of the wall too.
  ASSERT_TRUE(scene_.add("wall", box_at({0.5, 0.0, 0.55}, {0.1, 0.01, 0.3})));
  RobotCollisionChecker checker(*geometry_, &scene_);
  ASSERT_TRUE(
      checker.attach({"rod",
                      "katana_gripper_tool_frame",
                      box_at({0, 0, 0.1}, {0.01, 0.01, 0.15}),
                      {"katana_r_finger_link", "katana_l_finger_link", "katana_gripper_link"}}));
  const Eigen::VectorXd start = arm(0.7, 1.0, 0.5, 0.3, 0.0);
  const Eigen::VectorXd goal = arm(-0.7, 1.0, 0.5, 0.3, 0.0);
  ASSERT_TRUE(checker.is_valid(start));
  ASSERT_TRUE(checker.is_valid(goal));
  PlanOptions options;
  options.time_limit = 5.0;
  auto plan = plan_arm_path(*chain_, start, goal, checker, options);
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->status, PlanStatus::kSolved);
  expect_path_valid(plan->path, checker, options.max_check_step);
}

TEST(BasePlanning, YawIsUnwrappedAcrossPi) {
  const auto v = to_vectors({{0, 0, 3.0}, {1, 0, -3.0}, {2, 0, 3.1}});
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v[1][2], 3.0 + (2 * 3.141592653589793 - 6.0), 1e-12);
  EXPECT_NEAR(v[2][2], 3.1, 1e-12);
}

TEST(Concurrency, CheckerAndIkFromTwoThreads) {
  const RobotModel model = testing::katana();
  auto geometry = RobotGeometry::create(model);
  auto chain = KinematicChain::create(model, "arm");
  ASSERT_TRUE(geometry && chain);
  Scene scene;
  ASSERT_TRUE(scene.add("floor", box_at({0, 0, -0.05}, {2, 2, 0.05})));
  const RobotCollisionChecker checker(*geometry, &scene);
  const IkTarget target =
      IkTarget::position_approach(Eigen::Vector3d(0.30, 0.1, 0.25), Eigen::Vector3d(0, 0, -1));
  auto reference = solve_ik(*chain, target, model.home_configuration(), {}, &checker);
  ASSERT_TRUE(reference.has_value());
  std::vector<Eigen::VectorXd> answers(2);
  auto work = [&](int i) {
    for (int k = 0; k < 20; ++k) {
      auto r = solve_ik(*chain, target, model.home_configuration(), {}, &checker);
      if (r) answers[i] = r->q;
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(answers[0], reference->q);
  EXPECT_EQ(answers[1], reference->q);
}

TEST(BasePlanning, ThroughADoorInSE2) {
  quiet_ompl_logging();
  const RobotModel model = testing::katana();
  auto geometry = RobotGeometry::create(model);
  ASSERT_TRUE(geometry.has_value());
  Scene scene;
  // A wall across y = 0 from x = -3 to 3 with a 0.8 m door at x in [0.6, 1.4].
  ASSERT_TRUE(scene.add("wall_left", box_at({-1.2, 0.0, 0.5}, {1.8, 0.05, 0.5})));
  ASSERT_TRUE(scene.add("wall_right", box_at({2.2, 0.0, 0.5}, {0.8, 0.05, 0.5})));
  RobotCollisionChecker checker(*geometry, &scene);
  // Arm straight up over the base so the robot fits through the door.
  Eigen::VectorXd q = model.home_configuration();
  q[1] = 1.57;
  const RobotBaseValidity validity(checker, q);
  const Se2Pose start{0.0, -1.5, 0.0};
  const Se2Pose goal{0.0, 1.5, 3.0};
  ASSERT_TRUE(validity.is_valid(start));
  ASSERT_TRUE(validity.is_valid(goal));
  PlanOptions options;
  options.time_limit = 5.0;
  auto plan = plan_base_path(start, goal, {-3.0, 3.0, -3.0, 3.0}, validity, options);
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->status, PlanStatus::kSolved);
  ASSERT_GE(plan->path.size(), 3u);  // not a straight line: the wall is in the way
  for (size_t i = 0; i + 1 < plan->path.size(); ++i) {
    const Se2Pose& a = plan->path[i];
    const Se2Pose& b = plan->path[i + 1];
    for (int k = 0; k <= 40; ++k) {
      const double t = k / 40.0;
      double dyaw = std::remainder(b.yaw - a.yaw, 2.0 * 3.141592653589793);
      ASSERT_TRUE(
          validity.is_valid({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.yaw + t * dyaw}))
          << "segment " << i;
    }
  }
  // The path as vectors for the trajectory code: yaw continuous, waypoints kept.
  const auto vectors = to_vectors(plan->path);
  ASSERT_EQ(vectors.size(), plan->path.size());
  for (size_t i = 0; i + 1 < vectors.size(); ++i) {
    EXPECT_LE(std::abs(vectors[i + 1][2] - vectors[i][2]), 3.141592653589793 + 1e-12);
    EXPECT_NEAR(std::remainder(vectors[i][2] - plan->path[i].yaw, 2 * 3.141592653589793), 0.0,
                1e-12);
  }
  auto timed =
      time_parameterize(vectors, Eigen::Vector3d(0.5, 0.5, 1.0), Eigen::Vector3d(0.5, 0.5, 1.0));
  ASSERT_TRUE(timed.has_value());
  EXPECT_GT(timed->duration(), 0.0);
  // Outside the workspace: an error, not a status.
  EXPECT_FALSE(plan_base_path({9, 9, 0}, goal, {-3, 3, -3, 3}, validity).has_value());
}

}  // namespace
}  // namespace kvp::geometry
