// The pictures the tools write, read back: kvp-scene on the world the simulator publishes for
// both deployed scenarios (real kvp-sim and kvp-scene processes, loopback DDS, domains 186 to
// 188), and kvp-plan --gltf on the 31-step MOBILE MANIPULATION plan. Each must be plain glTF 2.0
// (tests/support/gltf_doc.h), name its nodes, stand the objects on the tables, put the robot's
// links where forward kinematics puts them at the scenario's joints (1 mm), and keep every mesh
// inside the world's bounds.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "command.h"
#include "geometry/motion/base_planner.h"
#include "geometry/motion/kinematics.h"
#include "geometry/motion/urdf_loader.h"
#include "gltf_doc.h"
#include "process.h"

namespace {

namespace g = kvp::geometry;
namespace fs = std::filesystem;
using kvp::test::GltfDoc;

const std::string kDeploy = KVP_DEPLOY_DIR;

struct Scenario {
  std::string file, robot, model;
  std::map<std::string, double> joints;
  double x = 0, y = 0, yaw = 0;
  std::vector<std::string> objects, tables;
};

// The scenario files' robots and what the pictures must name (deploy/scenarios/*.yaml).
Scenario force_sensing() {
  return {"force_sensing.yaml",
          "lwr1",
          "lwr_table.urdf",
          {{"lwr_joint_1", 0.0},
           {"lwr_joint_2", 0.5},
           {"lwr_joint_3", 0.0},
           {"lwr_joint_4", -1.2},
           {"lwr_joint_5", 0.0},
           {"lwr_joint_6", 0.6},
           {"lwr_joint_7", 0.0}},
          0.0,
          0.0,
          0.0,
          {"c1", "c2", "c3"},
          {"table_source", "table_target"}};
}

Scenario mobile_manipulation() {
  return {"mobile_manipulation.yaml",
          "robotino1",
          "katana_robotino.urdf",
          {{"katana_motor1_pan_joint", 0.0},
           {"katana_motor2_lift_joint", 2.0},
           {"katana_motor3_lift_joint", -2.0},
           {"katana_motor4_lift_joint", -1.0},
           {"katana_motor5_wrist_roll_joint", 0.0}},
          0.0,
          -1.5,
          0.0,
          {"b1", "b2", "b3"},
          {"table_s_b1", "table_s_b2"}};
}

// The robot's links are children of "robot:<id>" where forward kinematics puts them; returns
// the world box of its link meshes.
g::Aabb expect_robot_at(const GltfDoc& doc, const Scenario& s) {
  auto model = g::load_robot_model(kDeploy + "/models/" + s.model);
  EXPECT_TRUE(model) << model.error().message;
  g::Aabb box;
  if (!model) return box;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dof());
  for (int i = 0; i < model->dof(); ++i) {
    q[i] = std::clamp(0.0, model->lower_limits()[i], model->upper_limits()[i]);
  }
  for (const auto& [name, value] : s.joints)
    q[model->joint(*model->find_joint(name)).q_index] = value;
  const g::Pose X_WB = g::to_pose(g::Se2Pose{s.x, s.y, s.yaw});
  const auto X_BL = g::forward_kinematics(*model, q);
  const int robot = doc.find("robot:" + s.robot);
  EXPECT_GE(robot, 0) << s.robot;
  for (size_t l = 0; l < X_BL.size(); ++l) {
    const std::string& name = model->link(static_cast<int>(l)).name;
    const int n = doc.find(name);
    if (n < 0) {
      ADD_FAILURE() << "no node " << name;
      continue;
    }
    EXPECT_EQ(doc.nodes[n].parent, robot) << name;
    const Eigen::Vector3d p = (X_WB * X_BL[l]).translation();
    EXPECT_LT((doc.nodes[n].world.topRightCorner<3, 1>() - p).norm(), 1e-3) << name;
    if (doc.nodes[n].mesh >= 0) box.extend(doc.nodes[n].bounds);
  }
  return box;
}

// Each object stands on a table or on another object (bottom on its top within 1 mm, its
// footprint inside); returns the box of the tables and objects.
g::Aabb expect_objects_on_tables(const GltfDoc& doc, const Scenario& s) {
  g::Aabb box;
  std::vector<g::Aabb> supports;
  for (const auto& t : s.tables) {
    const int n = doc.find(t);
    EXPECT_GE(n, 0) << t;
    if (n < 0) continue;
    EXPECT_EQ(doc.material_names.at(doc.nodes[n].material), "static");
    EXPECT_NEAR(doc.nodes[n].bounds.min().z(), 0.0, 1e-6) << t << " stands on the floor";
    supports.push_back(doc.nodes[n].bounds);
    box.extend(doc.nodes[n].bounds);
  }
  for (const auto& o : s.objects) {
    const int n = doc.find(o);
    EXPECT_GE(n, 0) << o;
    if (n < 0) continue;
    supports.push_back(doc.nodes[n].bounds);
    box.extend(doc.nodes[n].bounds);
  }
  for (const auto& o : s.objects) {
    const int n = doc.find(o);
    if (n < 0) continue;
    const g::Aabb& b = doc.nodes[n].bounds;
    bool rests = false;
    for (const auto& t : supports) {
      rests = rests || (std::abs(t.max().z() - b.min().z()) < 1e-3 &&
                        (b.min().head<2>().array() >= t.min().head<2>().array() - 1e-6).all() &&
                        (b.max().head<2>().array() <= t.max().head<2>().array() + 1e-6).all());
    }
    EXPECT_TRUE(rests) << o << " floats";
  }
  return box;
}

void expect_inside(const GltfDoc& doc, g::Aabb world) {
  world.min().array() -= 1e-6;
  world.max().array() += 1e-6;
  for (const auto& n : doc.nodes) {
    if (n.mesh >= 0) {
      EXPECT_TRUE(world.contains(n.bounds)) << n.name;
    }
  }
}

void scene_of(const Scenario& s, int domain, const std::string& out,
              const std::string& extra = "") {
  fs::remove(out);
  auto sim = kvp::test::ChildProcess::spawn({KVP_SIM_BIN, "--domain-id", std::to_string(domain),
                                             "--scenario", kDeploy + "/scenarios/" + s.file});
  ASSERT_TRUE(sim);
  ASSERT_TRUE(sim->wait_for_line("kvp-sim ready", std::chrono::seconds(20))) << sim->output();
  auto scene = kvp::test::run_command(
      fmt::format("{} --domain-id {} --timeout 30 -o {} {}", KVP_SCENE_BIN, domain, out, extra));
  ASSERT_EQ(scene.status, 0) << scene.out;
  EXPECT_NE(scene.out.find("1 robots"), std::string::npos) << scene.out;
  EXPECT_EQ(scene.out.find("skipped"), std::string::npos) << scene.out;
}

TEST(KvpScene, ForceSensingShowsTheLwrItsTablesAndTheContainersOnThem) {
  const Scenario s = force_sensing();
  const std::string out = (fs::temp_directory_path() / "kvp_scene_cli_fs.gltf").string();
  scene_of(s, 186, out);
  const auto doc = GltfDoc::read(out);
  auto model = g::load_robot_model(kDeploy + "/models/" + s.model);
  ASSERT_TRUE(model);
  // root, 2 tables, 3 containers, the robot and its links.
  EXPECT_EQ(doc.nodes.size(), 1 + 2 + 3 + 1 + model->links().size());
  g::Aabb world = expect_objects_on_tables(doc, s);
  world.extend(expect_robot_at(doc, s));
  expect_inside(doc, world);
}

TEST(KvpScene, MobileManipulationShowsTheRobotinoKatanaTablesAndBlocks) {
  const Scenario s = mobile_manipulation();
  const std::string out = (fs::temp_directory_path() / "kvp_scene_cli_mm.glb").string();
  scene_of(s, 187, out);
  const auto doc = GltfDoc::read(out);
  auto model = g::load_robot_model(kDeploy + "/models/" + s.model);
  ASSERT_TRUE(model);
  EXPECT_EQ(doc.nodes.size(), 1 + 2 + 3 + 1 + model->links().size());
  g::Aabb world = expect_objects_on_tables(doc, s);
  world.extend(expect_robot_at(doc, s));
  expect_inside(doc, world);
}

// The 31-step plan: one swept volume per step that moves the arm, named by its step id in the
// plan's JSON (the same run's plan), at the step's base pose.
TEST(KvpPlanGltf, TheThirtyOneStepMobilePlanNamesEverySweptVolumeByItsStep) {
  const Scenario s = mobile_manipulation();
  const std::string out = (fs::temp_directory_path() / "kvp_scene_cli_plan.gltf").string();
  fs::remove(out);
  const std::string args = fmt::format(
      "{} {}/domains/mobile_manipulation.kvp {}/domains/problems/stacking-03.kvp --world "
      "{}/scenarios/{}",
      KVP_PLAN_BIN, kDeploy, kDeploy, kDeploy, s.file);
  auto json = kvp::test::run_command(args + " --format json 2>/dev/null");
  ASSERT_EQ(json.status, 0) << json.out;
  auto plan = nlohmann::json::parse(json.out);
  auto run = kvp::test::run_command(args + " --gltf " + out);
  ASSERT_EQ(run.status, 0) << run.out;
  const auto doc = GltfDoc::read(out);
  int steps = 0;
  std::vector<std::pair<std::string, nlohmann::json>> moving;
  for (const auto& n : plan["nodes"]) {
    if (n["kind"] != "action") continue;
    ++steps;
    if (n.contains("motion") && n["motion"].contains("joints") &&
        n["motion"]["joints"]["points"].size() > 1) {
      moving.push_back({fmt::format("swept r1-s{}", n["step_id"].get<int>()), n["motion"]});
    }
  }
  EXPECT_EQ(steps, 31);
  ASSERT_FALSE(moving.empty());
  // The tables of the planning world (table_<location>: pads under the table locations).
  Scenario planned = s;
  planned.tables.clear();
  int swept = 0;
  for (const auto& n : doc.nodes) {
    if (n.name.rfind("table_", 0) == 0) planned.tables.push_back(n.name);
    swept += n.name.rfind("swept ", 0) == 0;
  }
  const int tables = static_cast<int>(planned.tables.size());
  g::Aabb world = expect_objects_on_tables(doc, planned);
  EXPECT_GE(tables, 2);
  world.extend(expect_robot_at(doc, s));
  EXPECT_EQ(swept, static_cast<int>(moving.size()));
  for (const auto& [name, motion] : moving) {
    const int n = doc.find(name);
    ASSERT_GE(n, 0) << name;
    EXPECT_EQ(doc.material_names.at(doc.nodes[n].material), "swept");
    // Near its own base pose: within the Katana's reach (base radius 0.19 m, arm ~0.8 m).
    const auto& base = motion["base"].back()["pose"];  // where the base stands for the step
    const Eigen::Vector3d b(base["x"].get<double>(), base["y"].get<double>(), 0.0);
    g::Aabb reach(b - Eigen::Vector3d(1.0, 1.0, 0.0), b + Eigen::Vector3d(1.0, 1.0, 1.2));
    EXPECT_TRUE(reach.contains(doc.nodes[n].bounds)) << name;
    world.extend(doc.nodes[n].bounds);
  }
  expect_inside(doc, world);
}

// kvp-scene --plan: the same plan's arm motions swept on the live world, named by their steps.
TEST(KvpScene, APlanDrawsItsStepsSweptVolumesOnTheLiveWorld) {
  const Scenario s = mobile_manipulation();
  const fs::path dir = fs::temp_directory_path();
  const std::string plan = (dir / "kvp_scene_cli_plan.json").string();
  auto json = kvp::test::run_command(fmt::format(
      "{} {}/domains/mobile_manipulation.kvp {}/domains/problems/stacking-03.kvp --world "
      "{}/scenarios/{} --format json 2>/dev/null > {}",
      KVP_PLAN_BIN, kDeploy, kDeploy, kDeploy, s.file, plan));
  ASSERT_EQ(json.status, 0) << json.out;
  std::ifstream in(plan);
  const auto doc_plan = nlohmann::json::parse(in);
  const std::string out = (dir / "kvp_scene_cli_live_plan.gltf").string();
  scene_of(s, 188, out, "--plan " + plan);
  const auto doc = GltfDoc::read(out);
  size_t moving = 0;
  for (const auto& n : doc_plan["nodes"]) {
    if (n["kind"] != "action" || !n.contains("motion") || !n["motion"].contains("joints") ||
        n["motion"]["joints"]["points"].size() < 2) {
      continue;
    }
    ++moving;
    const std::string name = fmt::format("swept r1-s{}", n["step_id"].get<int>());
    const int k = doc.find(name);
    ASSERT_GE(k, 0) << name;
    EXPECT_EQ(doc.material_names.at(doc.nodes[k].material), "swept");
    const auto& base = n["motion"]["base"].back()["pose"];
    const Eigen::Vector3d b(base["x"].get<double>(), base["y"].get<double>(), 0.0);
    g::Aabb reach(b - Eigen::Vector3d(1.0, 1.0, 0.0), b + Eigen::Vector3d(1.0, 1.0, 1.2));
    EXPECT_TRUE(reach.contains(doc.nodes[k].bounds)) << name;
  }
  EXPECT_EQ(moving, 11u);
  int swept = 0;
  for (const auto& n : doc.nodes) swept += n.name.rfind("swept ", 0) == 0;
  EXPECT_EQ(swept, static_cast<int>(moving));
  g::Aabb world = expect_objects_on_tables(doc, s);
  world.extend(expect_robot_at(doc, s));
}

}  // namespace
