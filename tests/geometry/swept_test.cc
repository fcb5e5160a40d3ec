#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry/queries.h"
#include "geometry/scene.h"
#include "geometry/shapes.h"
#include "geometry/swept.h"

namespace kvp::geometry {
namespace {

ConvexSet box_set(double half, const Pose& offset = Pose::Identity()) {
  return *ConvexSet::create({*make_box({half, half, half})}, offset);
}

TEST(Swept, StraightPathHitsThinWallThatSamplesMiss) {
  const std::vector<ConvexSet> links{box_set(0.05)};
  std::vector<Eigen::VectorXd> sampled;
  SweepKinematics kin;
  kin.link_poses = [&](const Eigen::VectorXd& q) {
    sampled.push_back(q);
    return std::vector<Pose>{make_translation(q[0], 0, 0)};
  };
  kin.joint_axes = [](const Eigen::VectorXd&) {
    return std::vector<JointAxis>{{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), false}};
  };
  kin.link_joints = {{0}};
  const std::vector<Eigen::VectorXd> path{Eigen::VectorXd::Constant(1, -1.0),
                                          Eigen::VectorXd::Constant(1, 1.0)};
  Scene scene;
  ASSERT_TRUE(scene.add(
      "wall", *ConvexSet::create({*make_box({0.0005, 0.5, 0.5})}, make_translation(0.3, 0, 0))));
  auto swept = sweep(links, kin, path);
  ASSERT_TRUE(swept) << swept.error().what();
  EXPECT_LT(swept->max_bound, 1e-12);  // a translation has no chord error
  ASSERT_FALSE(sampled.empty());
  for (const auto& q : sampled) {
    EXPECT_FALSE(scene.collides(*links[0].with_pose(make_translation(q[0], 0, 0))))
        << "sample at " << q[0];
  }
  EXPECT_TRUE(scene.collides(swept->set));
  EXPECT_EQ(scene.colliding(swept->set), std::vector<std::string>{"wall"});
  EXPECT_NEAR(swept->set.volume(), 0.1 * 0.1 * 2.1, 1e-9);
  auto err = measure_sweep_error(*swept, links, kin, path, 100);
  ASSERT_TRUE(err);
  EXPECT_LT(*err, 1e-9);
}

struct Arm {  // one revolute joint about z at the origin; a small box 1 m out along x
  std::vector<ConvexSet> links{box_set(0.02, make_translation(1.0, 0, 0))};
  std::vector<double> angles;
  SweepKinematics kin(bool axes) {
    SweepKinematics k;
    k.link_poses = [this](const Eigen::VectorXd& q) {
      angles.push_back(q[0]);
      Pose p = Pose::Identity();
      p.rotate(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()));
      return std::vector<Pose>{p};
    };
    if (axes) {
      k.joint_axes = [](const Eigen::VectorXd&) {
        return std::vector<JointAxis>{{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), true}};
      };
      k.link_joints = {{0}};
    }
    return k;
  }
};

void rotating_case(bool analytic) {
  Arm arm;
  const auto kin = arm.kin(analytic);
  const std::vector<Eigen::VectorXd> path{Eigen::VectorXd::Constant(1, 0.0),
                                          Eigen::VectorXd::Constant(1, M_PI / 2)};
  SweepOptions opt;
  opt.tolerance = 0.005;
  auto swept = sweep(arm.links, kin, path, opt);
  ASSERT_TRUE(swept) << swept.error().what();
  EXPECT_EQ(swept->analytic_bound, analytic);
  EXPECT_LE(swept->max_bound, opt.tolerance);
  EXPECT_GT(swept->subsegments, 4u);
  // A thin radial plate in the middle of the widest gap between sampled angles.
  std::vector<double> a = arm.angles;
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  double gap = 0, mid = 0;
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    if (a[i + 1] - a[i] > gap) {
      gap = a[i + 1] - a[i];
      mid = 0.5 * (a[i] + a[i + 1]);
    }
  }
  Pose plate = Pose::Identity();
  plate.rotate(Eigen::AngleAxisd(mid, Eigen::Vector3d::UnitZ()));
  plate.translate(Eigen::Vector3d(1.0, 0, 0));
  Scene scene;
  ASSERT_TRUE(scene.add("plate", *ConvexSet::create({*make_box({0.01, 0.0005, 0.01})}, plate)));
  for (double q : a) {
    Pose p = Pose::Identity();
    p.rotate(Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()));
    EXPECT_FALSE(scene.collides(*arm.links[0].with_pose(p * arm.links[0].pose())))
        << "sampled angle " << q;
  }
  EXPECT_TRUE(scene.collides(swept->set));
  // Error against a fine reference is within the tolerance; inflation makes it conservative.
  auto err = measure_sweep_error(*swept, arm.links, kin, path, 400);
  ASSERT_TRUE(err);
  EXPECT_LE(*err, opt.tolerance);
  EXPECT_GT(*err, 0.0);
  opt.inflate = true;
  auto fat = sweep(arm.links, kin, path, opt);
  ASSERT_TRUE(fat);
  auto fat_err = measure_sweep_error(*fat, arm.links, kin, path, 400);
  ASSERT_TRUE(fat_err);
  EXPECT_LT(*fat_err, 1e-9);
  // Halving the tolerance roughly doubles the sub-segments (quadratic convergence).
  opt.inflate = false;
  opt.tolerance = 0.005 / 4;
  auto fine = sweep(arm.links, kin, path, opt);
  ASSERT_TRUE(fine);
  EXPECT_GE(fine->subsegments, 2 * swept->subsegments - 1);
  EXPECT_LE(fine->subsegments, 2 * swept->subsegments + 1);
}

TEST(Swept, RotatingPathAnalyticBound) { rotating_case(true); }
TEST(Swept, RotatingPathMidpointBound) { rotating_case(false); }

TEST(Swept, TwoJointChainStaysWithinTolerance) {
  // Planar 2R arm: link 0 (0.5 m) about z at the origin, link 1 (0.4 m) about z at its tip.
  const std::vector<ConvexSet> links{
      *ConvexSet::create({*make_box({0.25, 0.03, 0.03})}, make_translation(0.25, 0, 0)),
      *ConvexSet::create({*make_box({0.2, 0.02, 0.02})}, make_translation(0.2, 0, 0))};
  auto fk = [](const Eigen::VectorXd& q) {
    Pose p0 = Pose::Identity();
    p0.rotate(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()));
    Pose p1 = p0 * make_translation(0.5, 0, 0);
    p1.rotate(Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitZ()));
    return std::vector<Pose>{p0, p1};
  };
  SweepKinematics kin;
  kin.link_poses = fk;
  kin.joint_axes = [fk](const Eigen::VectorXd& q) {
    const auto p = fk(q);
    return std::vector<JointAxis>{{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), true},
                                  {p[1].translation(), Eigen::Vector3d::UnitZ(), true}};
  };
  kin.link_joints = {{0}, {0, 1}};
  const std::vector<Eigen::VectorXd> path{Eigen::Vector2d(0, 0), Eigen::Vector2d(1.2, -2.0),
                                          Eigen::Vector2d(-0.5, 1.0)};
  auto swept = sweep(links, kin, path, {.tolerance = 0.005});
  ASSERT_TRUE(swept) << swept.error().what();
  auto err = measure_sweep_error(*swept, links, kin, path, 300);
  ASSERT_TRUE(err);
  EXPECT_LE(*err, 0.005);
  EXPECT_EQ(swept->piece_link.size(), swept->set.size());
  EXPECT_EQ(swept->piece_bound.size(), swept->set.size());
  // Reduced hulls keep their budget and add the reduction error to the bound.
  auto reduced = sweep(links, kin, path, {.tolerance = 0.005, .max_vertices_per_hull = 8});
  ASSERT_TRUE(reduced);
  for (const auto& p : reduced->set.pieces()) EXPECT_LE(p.vertex_count(), 8u);
}

TEST(SweptErrors, BadInput) {
  const std::vector<ConvexSet> links{box_set(0.05)};
  SweepKinematics kin;
  kin.link_poses = [](const Eigen::VectorXd& q) {
    return std::vector<Pose>{make_translation(q[0], 0, 0)};
  };
  const std::vector<Eigen::VectorXd> path{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
  EXPECT_EQ(sweep({}, kin, path).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(sweep(links, kin, {}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(sweep(links, kin, path, {.tolerance = 0}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(sweep(links, kin, {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2)}).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(sweep(links, kin, {Eigen::VectorXd::Constant(1, std::nan(""))}).error().code,
            ErrorCode::kNonFinite);
  SweepKinematics wrong = kin;
  wrong.link_poses = [](const Eigen::VectorXd&) { return std::vector<Pose>(2, Pose::Identity()); };
  EXPECT_EQ(sweep(links, wrong, path).error().code, ErrorCode::kInvalidArgument);
  SweepKinematics nan_fk = kin;
  nan_fk.link_poses = [](const Eigen::VectorXd&) {
    return std::vector<Pose>{make_translation(std::nan(""), 0, 0)};
  };
  EXPECT_EQ(sweep(links, nan_fk, path).error().code, ErrorCode::kNonFinite);
  SweepKinematics bad_joints = kin;
  bad_joints.joint_axes = [](const Eigen::VectorXd&) { return std::vector<JointAxis>(1); };
  bad_joints.link_joints = {{3}};
  EXPECT_EQ(sweep(links, bad_joints, path).error().code, ErrorCode::kInvalidArgument);
  // One waypoint: the links where they are.
  auto still = sweep(links, kin, {Eigen::VectorXd::Zero(1)});
  ASSERT_TRUE(still);
  EXPECT_NEAR(still->set.volume(), 0.001, 1e-12);
}

}  // namespace
}  // namespace kvp::geometry
