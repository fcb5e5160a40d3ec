#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/motion/robot_model.h"
#include "geometry/motion/urdf_loader.h"
#include "test_models.h"

namespace kvp::geometry {
namespace {

using testing::katana;
using testing::lwr;

// A two-joint URDF with a placeholder for one element, to build broken variants.
std::string two_link_urdf(
    const std::string& joint2_parent = "l1",
    const std::string& limit2 = R"(lower="-1" upper="1" velocity="1" effort="1")",
    const std::string& l2_collision = "") {
  return R"(<robot name="two">
  <link name="l0"/>
  <link name="l1"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="l2">)" +
         l2_collision + R"(</link>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link=")" +
         joint2_parent + R"("/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit )" +
         limit2 + R"(/></joint>
</robot>)";
}

TEST(RobotModel, KatanaOnRobotinoHasArmGripperAndCamera) {
  const RobotModel model = katana();
  EXPECT_EQ(model.dof(), 7);  // 5 arm joints + 2 fingers
  EXPECT_EQ(model.link(model.root_link()).name, "base_link");
  EXPECT_EQ(model.mobile_base_link(), "base_link");
  ASSERT_NE(model.find_chain("arm"), nullptr);
  EXPECT_TRUE(model.find_link("camera_optical_frame").has_value());
  for (int j : model.movable_joints()) {
    const JointLimits& l = model.joint(j).limits;
    EXPECT_LT(l.lower, l.upper) << model.joint(j).name;
    EXPECT_GT(l.max_velocity, 0.0) << model.joint(j).name;
    EXPECT_TRUE(l.has_acceleration) << model.joint(j).name;
  }
  // Every arm link has collision geometry of its own.
  for (const char* name : {"katana_motor2_lift_link", "katana_motor3_lift_link",
                           "katana_motor4_lift_link", "katana_r_finger_link"}) {
    EXPECT_FALSE(model.link(*model.find_link(name)).collision.empty()) << name;
  }
}

TEST(RobotModel, LwrOnTableHasSevenArmJointsSensorAndParallelGripper) {
  const RobotModel model = lwr();
  EXPECT_EQ(model.dof(), 9);
  EXPECT_TRUE(model.mobile_base_link().empty());
  ASSERT_TRUE(model.find_link("lwr_ft_sensor_link"));
  const Joint& finger = model.joint(*model.find_joint("lwr_finger_left_joint"));
  EXPECT_EQ(finger.type, JointType::kPrismatic);
  // The joints are in tree order: each parent link's pose is known before its children.
  std::vector<char> known(model.links().size(), 0);
  known[model.root_link()] = 1;
  for (int j : model.joints_in_tree_order()) {
    EXPECT_TRUE(known[model.joint(j).parent_link]) << model.joint(j).name;
    known[model.joint(j).child_link] = 1;
  }
}

TEST(RobotModel, LimitsMatchTheUrdf) {
  const RobotModel model = katana();
  const Joint& pan = model.joint(*model.find_joint("katana_motor1_pan_joint"));
  EXPECT_DOUBLE_EQ(pan.limits.lower, -3.025528);
  EXPECT_DOUBLE_EQ(pan.limits.upper, 2.891097);
  EXPECT_DOUBLE_EQ(pan.limits.max_velocity, 2.208932);
  EXPECT_DOUBLE_EQ(pan.limits.max_acceleration, 2.0);
}

TEST(RobotModel, MissingLinkIsNamed) {
  auto model = parse_robot_model(two_link_urdf("nowhere"), ".");
  ASSERT_FALSE(model.has_value());
  EXPECT_NE(model.error().message.find("nowhere"), std::string::npos) << model.error().message;
}

TEST(RobotModel, MissingMeshIsNamed) {
  auto model = parse_robot_model(
      two_link_urdf("l1", R"(lower="-1" upper="1" velocity="1" effort="1")",
                    R"(<collision><geometry><mesh filename="meshes/absent.stl"/></geometry>
                       </collision>)"),
      "/tmp");
  ASSERT_FALSE(model.has_value());
  EXPECT_EQ(model.error().code, ErrorCode::kNotFound);
  EXPECT_NE(model.error().message.find("absent.stl"), std::string::npos) << model.error().message;
  EXPECT_NE(model.error().message.find("l2"), std::string::npos) << model.error().message;
}

TEST(RobotModel, ExistingMeshResolvesAgainstTheUrdfFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "kvp_motion_mesh_test";
  std::filesystem::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "piece.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  auto model = parse_robot_model(
      two_link_urdf("l1", R"(lower="-1" upper="1" velocity="1" effort="1")",
                    R"(<collision><geometry><mesh filename="meshes/piece.obj"/></geometry>
                       </collision>)"),
      dir);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  const Link& l2 = model->link(*model->find_link("l2"));
  ASSERT_EQ(l2.collision.size(), 1u);
  EXPECT_EQ(l2.collision[0].kind, CollisionShape::Kind::kMesh);
  EXPECT_TRUE(std::filesystem::equivalent(l2.collision[0].mesh_path, dir / "meshes/piece.obj"));
  std::filesystem::remove_all(dir);
}

TEST(RobotModel, BadLimitsAreNamed) {
  for (const std::string limit : {R"(lower="1" upper="-1" velocity="1" effort="1")",
                                  R"(lower="-1" upper="1" velocity="0" effort="1")",
                                  R"(lower="-1" upper="1" velocity="-2" effort="1")"}) {
    auto model = parse_robot_model(two_link_urdf("l1", limit), ".");
    ASSERT_FALSE(model.has_value()) << limit;
    EXPECT_NE(model.error().message.find("j2"), std::string::npos) << model.error().message;
  }
}

TEST(RobotModel, SidecarErrorsAreNamed) {
  auto unknown =
      parse_robot_model(two_link_urdf(), ".", "joint_limits:\n  jx: {max_acceleration: 1}\n");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("jx"), std::string::npos);
  auto negative =
      parse_robot_model(two_link_urdf(), ".", "joint_limits:\n  j1: {max_acceleration: -1}\n");
  ASSERT_FALSE(negative.has_value());
  EXPECT_NE(negative.error().message.find("j1"), std::string::npos);
  auto chain = parse_robot_model(two_link_urdf(), ".", "chains:\n  arm: {base: l0, tip: lx}\n");
  ASSERT_FALSE(chain.has_value());
  EXPECT_NE(chain.error().message.find("lx"), std::string::npos);
}

TEST(RobotModel, MalformedUrdfIsAnErrorNotACrash) {
  auto model = parse_robot_model("<robot name='x'><link name='a'></robot", ".");
  EXPECT_FALSE(model.has_value());
  auto missing = load_robot_model("/nonexistent/robot.urdf");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kIoError);
}

TEST(RobotModel, ConfigurationOutsideLimitsIsRejectedByJoint) {
  const RobotModel model = katana();
  Eigen::VectorXd q = model.home_configuration();
  EXPECT_TRUE(model.check_configuration(q).has_value());
  const int pan = model.joint(*model.find_joint("katana_motor2_lift_joint")).q_index;
  q[pan] = model.upper_limits()[pan] + 0.1;
  auto result = model.check_configuration(q);
  ASSERT_FALSE(result.has_value());
  EXPECT_NE(result.error().message.find("katana_motor2_lift_joint"), std::string::npos);
  EXPECT_FALSE(model.check_configuration(Eigen::VectorXd::Zero(3)).has_value());
  q = model.home_configuration();
  q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(model.check_configuration(q).has_value());
}

TEST(RobotModel, SelfCollisionSkipsAdjacentRigidAndDisabledPairs) {
  const RobotModel model = katana();
  auto id = [&](const char* name) { return *model.find_link(name); };
  // Adjacent through one movable joint.
  EXPECT_FALSE(
      model.self_collision_enabled(id("katana_motor2_lift_link"), id("katana_motor3_lift_link")));
  // Rigidly connected through fixed joints.
  EXPECT_FALSE(model.self_collision_enabled(id("base_link"), id("camera_link")));
  // Adjacent bodies: the gripper link is fixed to the roll link, which joint 5 joins to link 4.
  EXPECT_FALSE(
      model.self_collision_enabled(id("katana_gripper_link"), id("katana_motor4_lift_link")));
  // Disabled by the sidecar.
  EXPECT_FALSE(
      model.self_collision_enabled(id("katana_r_finger_link"), id("katana_l_finger_link")));
  // Two joints apart: checked.
  EXPECT_TRUE(
      model.self_collision_enabled(id("katana_motor2_lift_link"), id("katana_motor4_lift_link")));
  EXPECT_TRUE(model.self_collision_enabled(id("camera_mast_link"), id("katana_gripper_link")));
  EXPECT_TRUE(
      model.self_collision_enabled(id("katana_motor4_lift_link"), id("katana_motor2_lift_link")));
}

}  // namespace
}  // namespace kvp::geometry
