#include "geometry/motion/robot_collision.h"

#include <gtest/gtest.h>

#include "geometry/mesh.h"
#include "geometry/motion/inverse_kinematics.h"
#include "geometry/motion/kinematics.h"
#include "geometry/shapes.h"

#include <filesystem>
#include <fstream>
#include "test_models.h"

namespace kvp::geometry {
namespace {

ConvexSet box_at(const Eigen::Vector3d& center, const Eigen::Vector3d& half) {
  auto piece = make_box(half);
  EXPECT_TRUE(piece.has_value());
  auto set = ConvexSet::create({*piece}, make_translation(center.x(), center.y(), center.z()));
  EXPECT_TRUE(set.has_value());
  return *set;
}

// Three links in a row along x; folding joint 2 back lays link 3 over link 1.
constexpr const char* kFoldingArm = R"(<robot name="fold">
  <link name="l1"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.9 0.1 0.1"/></geometry>
  </collision></link>
  <link name="l2"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.2 0.1 0.1"/></geometry>
  </collision></link>
  <link name="l3"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.9 0.1 0.1"/></geometry>
  </collision></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" velocity="1" effort="1"/></joint>
</robot>)";

TEST(RobotCollision, SelfCollisionOfNonAdjacentLinks) {
  auto model = parse_robot_model(kFoldingArm, ".");
  ASSERT_TRUE(model.has_value()) << model.error().message;
  auto geometry = RobotGeometry::create(*model);
  ASSERT_TRUE(geometry.has_value()) << geometry.error().message;
  RobotCollisionChecker checker(*geometry, nullptr);
  EXPECT_TRUE(checker.is_valid(Eigen::Vector2d(0.0, 0.0)));
  // Folded: link 2 points back along -x, link 3 continues back over link 1.
  const CollisionReport folded = checker.check(Pose::Identity(), Eigen::Vector2d(3.0, 0.0));
  EXPECT_TRUE(folded.in_collision);
  EXPECT_TRUE((folded.first == "l1" && folded.second == "l3") ||
              (folded.first == "l3" && folded.second == "l1"))
      << folded.first << " " << folded.second;
  // Adjacent links overlap at every joint but are never checked.
  EXPECT_TRUE(checker.is_valid(Eigen::Vector2d(1.5, -1.5)));
  checker.set_check_self(false);
  EXPECT_TRUE(checker.is_valid(Eigen::Vector2d(3.0, 0.0)));
  EXPECT_EQ(checker.check_count(), 4u);
}

TEST(RobotCollision, CylindersAreCircumscribed) {
  CollisionShape cylinder;
  cylinder.kind = CollisionShape::Kind::kCylinder;
  cylinder.size = Eigen::Vector3d(0.1, 0.1, 0.4);
  auto piece = shape_piece(cylinder, "l");
  ASSERT_TRUE(piece.has_value()) << piece.error().message;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * 3.141592653589793 * i / 64;
    EXPECT_TRUE(
        piece->contains(Eigen::Vector3d(0.1 * std::cos(a), 0.1 * std::sin(a), 0.19), 1e-12));
  }
  EXPECT_FALSE(piece->contains(Eigen::Vector3d(0.0, 0.0, 0.21)));
}

class KatanaScene : public ::testing::Test {
 protected:
  void SetUp() override {
    geometry_ = std::make_unique<RobotGeometry>(*RobotGeometry::create(model_));
    chain_ = std::make_unique<KinematicChain>(*KinematicChain::create(model_, "arm"));
    home_ = model_.home_configuration();
    tool_ = chain_->tip_pose(home_).translation();
  }
  RobotModel model_ = testing::katana();
  std::unique_ptr<RobotGeometry> geometry_;
  std::unique_ptr<KinematicChain> chain_;
  Eigen::VectorXd home_;
  Eigen::Vector3d tool_;
  Scene scene_;
};

TEST_F(KatanaScene, HomeIsFreeAndAnObstacleAtTheWristCollides) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  EXPECT_TRUE(checker.is_valid(home_));
  // At home the arm is stretched forward: a box around the wrist, 0.1 m behind the tool.
  ASSERT_TRUE(scene_.add("crate", box_at(tool_ - Eigen::Vector3d(0.1, 0, 0), {0.03, 0.1, 0.1})));
  const CollisionReport report = checker.check(Pose::Identity(), home_);
  EXPECT_TRUE(report.in_collision);
  EXPECT_EQ(report.second, "crate");
  EXPECT_TRUE(report.first.starts_with("katana_")) << report.first;
  // The same configuration with the base 1 m back is free.
  EXPECT_TRUE(checker.is_valid_at(make_translation(-1.0, 0, 0), home_));
  checker.set_scene_exclusions({"crate"});
  EXPECT_TRUE(checker.is_valid(home_));
}

TEST_F(KatanaScene, HeldObjectMovesWithTheGripper) {
  // A 0.2 m rod held along the approach axis, sticking out 0.15 m beyond the tool frame.
  ConvexSet rod = box_at(Eigen::Vector3d(0, 0, 0.05), {0.01, 0.01, 0.1});
  ASSERT_TRUE(scene_.add("post", box_at(tool_ + Eigen::Vector3d(0.12, 0, 0), {0.02, 0.02, 0.2})));
  RobotCollisionChecker checker(*geometry_, &scene_);
  EXPECT_TRUE(checker.is_valid(home_));
  ASSERT_TRUE(
      checker.attach({"rod",
                      "katana_gripper_tool_frame",
                      rod,
                      {"katana_r_finger_link", "katana_l_finger_link", "katana_gripper_link"}}));
  const CollisionReport report = checker.check(Pose::Identity(), home_);
  EXPECT_TRUE(report.in_collision);
  EXPECT_EQ(report.first, "rod");
  EXPECT_EQ(report.second, "post");
  // Pan the arm away: rod and arm are free again.
  Eigen::VectorXd q = home_;
  q[0] = 1.0;
  EXPECT_TRUE(checker.is_valid(q));
  EXPECT_FALSE(checker.attach({"ghost", "no_such_link", rod, {}}).has_value());
}

TEST_F(KatanaScene, CollisionFreeIkRejectsSolutionsInsideObstacles) {
  RobotCollisionChecker checker(*geometry_, &scene_);
  const IkTarget target =
      IkTarget::position_approach(Eigen::Vector3d(0.30, 0.1, 0.25), Eigen::Vector3d(0, 0, -1));
  auto free = solve_ik(*chain_, target, home_, {}, &checker);
  ASSERT_TRUE(free.has_value());
  ASSERT_EQ(free->status, IkStatus::kSolved);
  EXPECT_TRUE(checker.is_valid(free->q));
  // A block enclosing the target: the fingers would be inside it, so every solution collides.
  ASSERT_TRUE(scene_.add("block", box_at(Eigen::Vector3d(0.30, 0.1, 0.25), {0.05, 0.05, 0.05})));
  auto blocked = solve_ik(*chain_, target, home_, {}, &checker);
  ASSERT_TRUE(blocked.has_value());
  EXPECT_EQ(blocked->status, IkStatus::kInCollision);
  EXPECT_GT(blocked->collision_rejections, 0);
}

}  // namespace
}  // namespace kvp::geometry

namespace kvp::geometry {
namespace {

TEST(RobotGeometryMesh, CollisionMeshGoesThroughTheDecompositionCache) {
  // An L-shaped prism written as OBJ, used as a link's collision mesh (scaled by 0.5).
  const auto dir = std::filesystem::temp_directory_path() / "kvp_motion_mesh_geometry";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "cache");
  const TriangleMesh mesh = make_l_prism_mesh(0.4, 0.3, 0.08, 0.1);
  {
    std::ofstream obj(dir / "l.obj");
    for (const auto& v : mesh.vertices)
      obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : mesh.triangles) {
      obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
    }
  }
  auto model = parse_robot_model(R"(<robot name="m"><link name="a"/>
    <link name="b"><collision><origin xyz="1 0 0"/>
      <geometry><mesh filename="l.obj" scale="0.5 0.5 0.5"/></geometry></collision></link>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)",
                                 dir);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  const DecompositionCache cache(dir / "cache");
  RobotGeometryOptions options;
  options.cache = &cache;
  auto geometry = RobotGeometry::create(*model, options);
  ASSERT_TRUE(geometry.has_value()) << geometry.error().message;
  const ConvexSet& set = geometry->link_set(*model->find_link("b"));
  ASSERT_GE(set.size(), 1u);
  // Every mesh vertex, scaled and moved by the collision origin, is covered by the pieces.
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = Eigen::Vector3d(1, 0, 0) + 0.5 * v;
    bool covered = false;
    for (const auto& piece : set.pieces()) covered |= piece.contains(p, 0.01);
    EXPECT_TRUE(covered) << p.transpose();
  }
  EXPECT_FALSE(std::filesystem::is_empty(dir / "cache"));
  // A second model load reads the cache and gives the same pieces.
  auto again = RobotGeometry::create(*model, options);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->link_set(*model->find_link("b")).vertex_count(), set.vertex_count());
  std::filesystem::remove_all(dir);
}

TEST(RobotGeometryMesh, NonUniformScaleIsRejected) {
  CollisionShape shape;
  shape.kind = CollisionShape::Kind::kMesh;
  shape.size = Eigen::Vector3d(1, 2, 1);
  shape.mesh_path = "/tmp/whatever.obj";
  auto pieces = shape_pieces(shape, "lk");
  ASSERT_FALSE(pieces.has_value());
  EXPECT_NE(pieces.error().message.find("lk"), std::string::npos);
}

}  // namespace
}  // namespace kvp::geometry
