// write_plan_volumes: the scene and the swept volumes of decoded motions as glTF.
#include "server/core/swept_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "geometry/shapes.h"

namespace kvp::server::core {
namespace {

namespace g = kvp::geometry;

const std::string kDeploy = KVP_DEPLOY_DIR;

std::shared_ptr<const GeometricRobot> robot() {
  static auto r = GeometricRobot::load(kDeploy + "/models/katana_robotino.urdf");
  if (!r) throw std::runtime_error(r.error());
  return *r;
}

MotionPayload pan_motion(const GeometricRobot& robot, double to) {
  MotionPayload m;
  m.base_goal = {0.2, -0.1, 0.3};
  for (int index : robot.arm->q_indices()) {
    m.joint_names.push_back(robot.model->joint(robot.model->movable_joints()[index]).name);
  }
  const Eigen::VectorXd park = robot.arm->extract(robot.park);
  std::vector<double> a(park.data(), park.data() + park.size()), b = a;
  b[0] = to;
  m.arm = {{0.0, a}, {1.0, b}};
  return m;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SweptExport, WritesTheSceneTheSweptVolumesAndTheRobot) {
  const auto r = robot();
  g::Scene scene;
  ASSERT_TRUE(scene.add("table_P0", g::ConvexSet({*g::make_box({0.2, 0.2, 0.05})})));
  const std::string path =
      (std::filesystem::temp_directory_path() / "kvp_swept_export_test.gltf").string();
  std::filesystem::remove(path);
  auto ok = write_plan_volumes(*r, scene, {pan_motion(*r, 1.0), pan_motion(*r, -1.0)}, path);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  const std::string text = read(path);
  for (const char* name : {"table_P0", "motion0_swept", "motion1_swept",
                           "motion1_katana_gripper_link", "motion0_base_link"}) {
    EXPECT_NE(text.find(name), std::string::npos) << name;
  }
  std::filesystem::remove(path);
  std::filesystem::remove(
      (std::filesystem::temp_directory_path() / "kvp_swept_export_test.bin").string());
}

TEST(SweptExport, BadMotionsAndPathsAreErrorsNamingTheElement) {
  const auto r = robot();
  g::Scene scene;
  const std::string path = (std::filesystem::temp_directory_path() / "kvp_x.glb").string();
  MotionPayload unknown = pan_motion(*r, 0.5);
  unknown.joint_names[1] = "elbow_of_nobody";
  auto e1 = write_plan_volumes(*r, scene, {unknown}, path);
  ASSERT_FALSE(e1.has_value());
  EXPECT_NE(e1.error().find("elbow_of_nobody"), std::string::npos) << e1.error();
  MotionPayload outside = pan_motion(*r, 9.0);
  auto e2 = write_plan_volumes(*r, scene, {outside}, path);
  ASSERT_FALSE(e2.has_value());
  EXPECT_NE(e2.error().find("katana_motor1_pan_joint"), std::string::npos) << e2.error();
  MotionPayload short_point = pan_motion(*r, 0.5);
  short_point.arm[1].q.pop_back();
  auto e3 = write_plan_volumes(*r, scene, {short_point}, path);
  ASSERT_FALSE(e3.has_value());
  EXPECT_NE(e3.error().find("point 1"), std::string::npos) << e3.error();
  auto e4 = write_plan_volumes(*r, scene, {pan_motion(*r, 0.5)}, "/tmp/volumes.stl");
  ASSERT_FALSE(e4.has_value());
  EXPECT_NE(e4.error().find("volumes.stl"), std::string::npos) << e4.error();
}

}  // namespace
}  // namespace kvp::server::core
