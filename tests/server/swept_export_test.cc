// write_plan_volumes: the scene, the robot's links at its world configuration and the swept
// volumes of decoded motions as glTF, read back by an independent reader (tests/support).
#include "server/core/swept_export.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>
#include <random>

#include "geometry/motion/base_planner.h"
#include "geometry/motion/kinematics.h"
#include "geometry/shapes.h"
#include "gltf_doc.h"

namespace kvp::server::core {
namespace {

namespace g = kvp::geometry;
namespace fs = std::filesystem;

const std::string kDeploy = KVP_DEPLOY_DIR;

g::Pose at(const Eigen::Vector3d& p) { return g::make_translation(p.x(), p.y(), p.z()); }

std::shared_ptr<const GeometricRobot> robot() {
  static auto r = GeometricRobot::load(kDeploy + "/models/katana_robotino.urdf");
  if (!r) throw std::runtime_error(r.error());
  return *r;
}

MotionPayload pan_motion(const GeometricRobot& robot, double to, Se2 base = {0.2, -0.1, 0.3}) {
  MotionPayload m;
  m.base_goal = base;
  for (int index : robot.arm->q_indices()) {
    m.joint_names.push_back(robot.model->joint(robot.model->movable_joints()[index]).name);
  }
  const Eigen::VectorXd park = robot.arm->extract(robot.park);
  std::vector<double> a(park.data(), park.data() + park.size()), b = a;
  b[0] = to;
  m.arm = {{0.0, a}, {1.0, b}};
  return m;
}

// Every link's world box at base pose X_WB over the motion's configurations.
g::Aabb reach(const GeometricRobot& r, const MotionPayload& m) {
  g::Aabb box;
  const g::Pose X_WB = g::to_pose(g::Se2Pose{m.base_goal.x, m.base_goal.y, m.base_goal.yaw});
  for (const auto& p : m.arm) {
    Eigen::VectorXd q = r.park;
    for (size_t k = 0; k < p.q.size(); ++k) {
      q[r.model->joint(*r.model->find_joint(m.joint_names[k])).q_index] = p.q[k];
    }
    std::vector<g::ConvexSet> placed;
    r.geometry->place(X_WB, q, placed);
    for (const auto& s : placed) {
      if (!s.empty()) box.extend(s.world_aabb());
    }
  }
  return box;
}

// Random world configurations: the picture's links sit where forward kinematics puts them
// (within 1 mm; the file stores doubles, so far closer), the swept volumes carry their steps'
// names and lie at their motions' base poses, every mesh inside the world's bounds.
TEST(SweptExport, RobotLinksMatchForwardKinematicsAndSweptVolumesAreNamedBySteps) {
  const auto r = robot();
  const g::RobotModel& model = *r->model;
  const fs::path dir = fs::temp_directory_path() / "kvp_swept_export_test";
  fs::create_directories(dir);
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    g::Scene scene;
    const Eigen::Vector3d table(1.0 + u(rng), 2 * u(rng) - 1, 0.05);
    ASSERT_TRUE(
        scene.add("table_P0", *g::ConvexSet::create({*g::make_box({0.2, 0.3, 0.05})}, at(table))));
    ASSERT_TRUE(scene.add("b1",
                          *g::ConvexSet::create({*g::make_box({0.025, 0.025, 0.025})},
                                                at(table + Eigen::Vector3d(0, 0, 0.075))),
                          g::Role::kMovable));
    RobotPlacement placement;
    placement.id = "robotino1";
    placement.base = {4 * u(rng) - 2, 4 * u(rng) - 2, 6 * u(rng) - 3};
    const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
    Eigen::VectorXd q = r->park;
    for (int i = 0; i < model.dof(); ++i) {
      const auto& joint = model.joint(model.movable_joints()[i]);
      q[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
      placement.joint_names.push_back(joint.name);
      placement.joint_positions.push_back(q[i]);
    }
    const std::vector<PlanMotion> motions{
        {2, 3, pan_motion(*r, 2 * u(rng) - 1, {table.x() - 0.5, table.y(), 0.0})},
        {2, 7, pan_motion(*r, 2 * u(rng) - 1, {table.x() - 0.5, table.y() + 0.2, 0.4})}};
    const std::string path = (dir / fmt::format("seed{}.gltf", seed)).string();
    auto ok = write_plan_volumes(*r, scene, motions, placement, path);
    ASSERT_TRUE(ok.has_value()) << ok.error();
    const auto doc = kvp::test::GltfDoc::read(path);

    // root, 2 scene objects, the robot node and its links, 2 swept volumes.
    EXPECT_EQ(doc.nodes.size(), 1 + 2 + 1 + model.links().size() + 2) << seed;
    const int robot_node = doc.find("robot:robotino1");
    ASSERT_GE(robot_node, 0);
    const g::Pose X_WB =
        g::to_pose(g::Se2Pose{placement.base.x, placement.base.y, placement.base.yaw});
    const auto X_BL = g::forward_kinematics(model, q);
    g::Aabb world_box = scene.find("table_P0")->world_aabb();
    world_box.extend(scene.find("b1")->world_aabb());
    for (size_t l = 0; l < X_BL.size(); ++l) {
      const int n = doc.find(model.link(static_cast<int>(l)).name);
      ASSERT_GE(n, 0) << model.link(static_cast<int>(l)).name;
      EXPECT_EQ(doc.nodes[n].parent, robot_node);
      const Eigen::Matrix4d expected = (X_WB * X_BL[l]).matrix();
      EXPECT_LT(
          (doc.nodes[n].world.topRightCorner<3, 1>() - expected.topRightCorner<3, 1>()).norm(),
          1e-3)
          << seed << " " << model.link(static_cast<int>(l)).name;
      EXPECT_LT((doc.nodes[n].world.topLeftCorner<3, 3>() - expected.topLeftCorner<3, 3>())
                    .cwiseAbs()
                    .maxCoeff(),
                1e-6);
    }
    std::vector<g::ConvexSet> placed;
    r->geometry->place(X_WB, q, placed);
    for (const auto& s : placed) {
      if (!s.empty()) world_box.extend(s.world_aabb());
    }
    for (const auto& m : motions) {
      const int n = doc.find(fmt::format("swept r{}-s{}", m.revision, m.step));
      ASSERT_GE(n, 0) << m.step;
      EXPECT_EQ(doc.material_names.at(doc.nodes[n].material), "swept");
      // Conservative but close: inside the robot's reach along the motion at its own base pose
      // (plus the hulls' inflation), not at the picture's robot.
      g::Aabb near = reach(*r, m.motion);
      near.min().array() -= 0.03;
      near.max().array() += 0.03;
      EXPECT_TRUE(near.contains(doc.nodes[n].bounds)) << seed << " step " << m.step;
      world_box.extend(near);
    }
    world_box.min().array() -= 1e-6;
    world_box.max().array() += 1e-6;
    for (const auto& n : doc.nodes) {
      if (n.mesh >= 0) {
        EXPECT_TRUE(world_box.contains(n.bounds)) << seed << " " << n.name;
      }
    }
  }
  fs::remove_all(dir);
}

TEST(SweptExport, PlanMotionsTakeTheStepIdsOfTheExportedPlan) {
  const auto r = robot();
  Node step;
  step.kind = Node::Kind::kAction;
  step.step_id = 5;
  step.payloads = {"not a motion", encode_motion(pan_motion(*r, 0.5))};
  Node goal;
  goal.step_id = 6;
  auto motions = plan_motions({step, goal}, 3);
  ASSERT_TRUE(motions.has_value()) << motions.error();
  ASSERT_EQ(motions->size(), 1u);
  EXPECT_EQ((*motions)[0].revision, 3u);
  EXPECT_EQ((*motions)[0].step, 5u);
  step.payloads = {"motion 1 base 1 2"};
  auto bad = plan_motions({step}, 3);
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().find("r3:5"), std::string::npos) << bad.error();
}

TEST(SweptExport, BadMotionsAndPathsAreErrorsNamingTheElement) {
  const auto r = robot();
  g::Scene scene;
  const std::string path = (fs::temp_directory_path() / "kvp_x.glb").string();
  auto write = [&](const MotionPayload& m, const std::string& p) {
    return write_plan_volumes(*r, scene, {{1, 4, m}}, RobotPlacement{}, p);
  };
  MotionPayload unknown = pan_motion(*r, 0.5);
  unknown.joint_names[1] = "elbow_of_nobody";
  auto e1 = write(unknown, path);
  ASSERT_FALSE(e1.has_value());
  EXPECT_NE(e1.error().find("elbow_of_nobody"), std::string::npos) << e1.error();
  EXPECT_NE(e1.error().find("swept r1-s4"), std::string::npos) << e1.error();
  auto e2 = write(pan_motion(*r, 9.0), path);
  ASSERT_FALSE(e2.has_value());
  EXPECT_NE(e2.error().find("katana_motor1_pan_joint"), std::string::npos) << e2.error();
  MotionPayload short_point = pan_motion(*r, 0.5);
  short_point.arm[1].q.pop_back();
  auto e3 = write(short_point, path);
  ASSERT_FALSE(e3.has_value());
  EXPECT_NE(e3.error().find("point 1"), std::string::npos) << e3.error();
  auto e4 = write(pan_motion(*r, 0.5), "/tmp/volumes.stl");
  ASSERT_FALSE(e4.has_value());
  EXPECT_NE(e4.error().find("volumes.stl"), std::string::npos) << e4.error();
  RobotPlacement wrong;
  wrong.joint_names = {"lwr_joint_1"};
  wrong.joint_positions = {0.0};
  auto e5 = write_plan_volumes(*r, scene, {}, wrong, path);
  ASSERT_FALSE(e5.has_value());
  EXPECT_NE(e5.error().find("lwr_joint_1"), std::string::npos) << e5.error();
}

}  // namespace
}  // namespace kvp::server::core
