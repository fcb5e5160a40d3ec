// The picture of a world state: tables inferred from its supports (support_tables.h) and robots
// with their real links (scene_picture.h), on seeded random worlds.
#include "server/core/scene_picture.h"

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

struct TrueTable {
  Eigen::Vector2d lo, hi;
  double top;
};

// Random worlds: 1-4 tables (tops 0.3-1.0 m, at most 0.3 m across, 1 m apart), objects of one
// shape resting on them, on each other and on the floor, one held in the air, locations where
// an object's centre would go (on tables, on stacks, on the floor).
TEST(SupportTables, RandomWorldsGiveOneTablePerSupportAtItsHeight) {
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const bool cylinders = seed % 2 == 0;
    const double half_h = 0.02 + 0.05 * u(rng), radius = 0.02 + 0.02 * u(rng);
    auto shape = [&](const Eigen::Vector3d& centre) {
      auto piece =
          cylinders ? *g::make_cylinder(radius, half_h) : *g::make_box({radius, radius, half_h});
      return *g::ConvexSet::create({piece}, at(centre));
    };
    std::vector<TrueTable> tables;
    std::vector<SupportObject> objects;
    std::vector<SupportLocation> locations;
    std::vector<int> object_table;  // -1: not on a table
    const int k = 1 + static_cast<int>(rng() % 4);
    for (int t = 0; t < k; ++t) {
      const Eigen::Vector2d c(1.3 * t, 3 * u(rng) - 1.5);
      const Eigen::Vector2d half(0.06 + 0.09 * u(rng), 0.06 + 0.09 * u(rng));
      tables.push_back({c - half, c + half, 0.3 + 0.7 * u(rng)});
      const TrueTable& tt = tables.back();
      auto on_table = [&]() {
        const Eigen::Vector2d span = (tt.hi - tt.lo).array() - 2 * radius;
        return Eigen::Vector2d(tt.lo.x() + radius + span.x() * u(rng),
                               tt.lo.y() + radius + span.y() * u(rng));
      };
      const int n_objects = static_cast<int>(rng() % 4);
      const int n_locations = (n_objects == 0 ? 1 : 0) + static_cast<int>(rng() % 3);
      for (int i = 0; i < n_objects; ++i) {
        const Eigen::Vector2d p = on_table();
        objects.push_back({fmt::format("o{}_{}", t, i), shape({p.x(), p.y(), tt.top + half_h})});
        object_table.push_back(t);
        if (rng() % 3 == 0) {  // a second one on top of it
          objects.push_back(
              {fmt::format("o{}_{}_up", t, i), shape({p.x(), p.y(), tt.top + 3 * half_h})});
          object_table.push_back(-1);
        }
      }
      for (int i = 0; i < n_locations; ++i) {
        const Eigen::Vector2d p = on_table();
        locations.push_back({fmt::format("l{}_{}", t, i), {p.x(), p.y(), tt.top + half_h}});
        if (rng() % 2 == 0) {  // a stacking level above it
          locations.push_back(
              {fmt::format("l{}_{}_up", t, i), {p.x(), p.y(), tt.top + 3 * half_h}});
        }
      }
    }
    objects.push_back({"on_floor", shape({-1.5, 0.0, half_h})});
    object_table.push_back(-1);
    objects.push_back({"in_hand", shape({-1.0, 1.0, 0.7}), true});
    object_table.push_back(-1);
    locations.push_back({"home", {-1.5, -1.0, half_h}});
    std::shuffle(locations.begin(), locations.end(), rng);

    const SupportOptions options;
    const auto got = infer_support_tables(objects, locations, options);
    ASSERT_EQ(got.size(), tables.size()) << "seed " << seed;
    for (const TrueTable& tt : tables) {
      const Eigen::Vector2d centre = (tt.lo + tt.hi) / 2;
      const SupportTable* match = nullptr;
      for (const auto& s : got) {
        if ((s.center.head<2>() - centre).norm() < 0.3) match = &s;
      }
      ASSERT_NE(match, nullptr) << "seed " << seed;
      EXPECT_NEAR(match->top(), tt.top, 1e-3) << "seed " << seed << " " << match->name;
      EXPECT_NEAR(match->center.z() - match->half_extents.z(), 0.0, 1e-9);  // on the floor
      // Within the true table grown by the margin and a typical object's footprint.
      const double slack = options.margin + radius + 1e-9;
      EXPECT_GE(match->center.x() - match->half_extents.x(), tt.lo.x() - slack) << seed;
      EXPECT_LE(match->center.x() + match->half_extents.x(), tt.hi.x() + slack) << seed;
      EXPECT_GE(match->center.y() - match->half_extents.y(), tt.lo.y() - slack) << seed;
      EXPECT_LE(match->center.y() + match->half_extents.y(), tt.hi.y() + slack) << seed;
      EXPECT_EQ(match->name.rfind("table_", 0), 0u);
    }
    // Every object on a table rests on the inferred one: inside its footprint, bottom on its top.
    for (size_t i = 0; i < objects.size(); ++i) {
      if (object_table[i] < 0) continue;
      const g::Aabb b = objects[i].set.world_aabb();
      bool rests = false;
      for (const auto& s : got) {
        rests =
            rests ||
            (std::abs(b.min().z() - s.top()) < 1e-3 &&
             (b.min().head<2>().array() >= (s.center - s.half_extents).head<2>().array()).all() &&
             (b.max().head<2>().array() <= (s.center + s.half_extents).head<2>().array()).all());
      }
      EXPECT_TRUE(rests) << "seed " << seed << " " << objects[i].name;
    }
  }
}

ModelSet& shipped() {
  static auto m = ModelSet::load(
      {kDeploy + "/models/katana_robotino.urdf", kDeploy + "/models/lwr_table.urdf"});
  if (!m) throw std::runtime_error(m.error());
  return *m;
}

// Robots are drawn with the model that has their joints, links where forward kinematics puts
// them at random joint values and base poses; a robot no model fits is reported, not drawn.
TEST(ScenePicture, RobotsWithTheirModelsLinksAtForwardKinematics) {
  const ModelSet& models = shipped();
  const fs::path dir = fs::temp_directory_path() / "kvp_scene_picture_test";
  fs::create_directories(dir);
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    WorldPicture world;
    world.objects.push_back({"c1", *g::ConvexSet::create({*g::make_cylinder(0.04, 0.06)},
                                                         g::make_translation(0.6, -0.4, 0.8))});
    world.locations.push_back({"target", {0.6, 0.4, 0.8}});
    std::vector<std::pair<const ModelSet::Model*, Eigen::VectorXd>> expected;
    for (const auto& m : models.models()) {
      PictureRobot r;
      r.id = fmt::format("r{}", expected.size());
      r.base = {4 * u(rng) - 2, 4 * u(rng) - 2, 6 * u(rng) - 3};
      const Eigen::VectorXd lo = m.model->lower_limits(), hi = m.model->upper_limits();
      Eigen::VectorXd q(m.model->dof());
      for (int i = 0; i < m.model->dof(); ++i) {
        q[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
        r.joint_names.push_back(m.model->joint(m.model->movable_joints()[i]).name);
        r.joint_positions.push_back(q[i]);
      }
      // Reported in another order than the model's: matched by name.
      std::vector<size_t> order(r.joint_names.size());
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      PictureRobot shuffled = r;
      for (size_t k = 0; k < order.size(); ++k) {
        shuffled.joint_names[k] = r.joint_names[order[k]];
        shuffled.joint_positions[k] = r.joint_positions[order[k]];
      }
      world.robots.push_back(shuffled);
      expected.push_back({&m, q});
    }
    world.robots.push_back({"ghost", {}, {"nope_joint"}, {0.0}});
    const PictureNodes picture = picture_nodes(world, models);
    ASSERT_EQ(picture.skipped.size(), 1u);
    EXPECT_NE(picture.skipped[0].find("ghost"), std::string::npos) << picture.skipped[0];
    EXPECT_NE(picture.skipped[0].find("nope_joint"), std::string::npos);
    const std::string path = (dir / fmt::format("seed{}.glb", seed)).string();
    ASSERT_TRUE(g::export_nodes(picture.nodes, path, g::ExportFormat::kGlb));
    const auto doc = kvp::test::GltfDoc::read(path);
    size_t links = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
      const auto& [m, q] = expected[i];
      links += m->model->links().size();
      const int robot_node = doc.find(fmt::format("robot:r{}", i));
      ASSERT_GE(robot_node, 0);
      const PictureRobot& r = world.robots[i];
      const g::Pose X_WB = g::to_pose(g::Se2Pose{r.base.x, r.base.y, r.base.yaw});
      const auto X_BL = g::forward_kinematics(*m->model, q);
      for (size_t l = 0; l < X_BL.size(); ++l) {
        int n = -1;
        for (size_t k = 0; k < doc.nodes.size(); ++k) {
          if (doc.nodes[k].parent == robot_node && doc.nodes[k].name == m->model->link(l).name)
            n = k;
        }
        ASSERT_GE(n, 0) << m->model->link(l).name;
        const Eigen::Vector3d p = (X_WB * X_BL[l]).translation();
        EXPECT_LT((doc.nodes[n].world.topRightCorner<3, 1>() - p).norm(), 1e-3)
            << seed << " " << m->model->link(l).name;
      }
    }
    // root, the two tables (the container's, the empty target's), c1, robots and their links.
    EXPECT_EQ(doc.nodes.size(), 1 + 2 + 1 + expected.size() + links);
    const int c1 = doc.find("c1");
    ASSERT_GE(c1, 0);
    EXPECT_LT((doc.nodes[c1].world.topRightCorner<3, 1>() - Eigen::Vector3d(0.6, -0.4, 0.8)).norm(),
              1e-9);
    ASSERT_GE(doc.find("table_target"), 0);
    EXPECT_NEAR(doc.nodes[doc.find("table_target")].bounds.max().z(), 0.74, 1e-6);
  }
  fs::remove_all(dir);
}

// A plan's motions are swept with the robot they name (or the only one), at their base pose, or
// where the robot stands when they have none; the others are reported, naming the step.
TEST(ScenePicture, PlanSweepsUseTheNamedRobotAndReportTheRest) {
  const ModelSet& models = shipped();
  WorldPicture world;
  world.robots.push_back({"robotino1", {-1.0, 2.0, 0.5}, {"katana_motor2_lift_joint"}, {1.0}});
  PictureNodes picture = picture_nodes(world, models);
  ASSERT_EQ(picture.robots.size(), 1u);
  StepMotion pan;
  pan.revision = 2;
  pan.step = 4;
  pan.motion.joint_names = {"katana_motor1_pan_joint"};
  pan.motion.arm = {{0.0, {0.0}}, {1.0, {1.5}}};
  StepMotion placed = pan;  // at its own base pose, far away
  placed.step = 5;
  placed.has_base = true;
  placed.motion.base_goal = {5.0, 5.0, 0.0};
  StepMotion other = pan;
  other.step = 6;
  other.robot_id = "lwr9";
  StepMotion bad = pan;
  bad.step = 7;
  bad.motion.joint_names = {"lwr_joint_1"};
  StepMotion still = pan;  // one point: nothing sweeps, nothing drawn, nothing reported
  still.step = 8;
  still.motion.arm.pop_back();
  append_plan_sweeps(picture, {pan, placed, other, bad, still});
  ASSERT_EQ(picture.skipped.size(), 2u);
  EXPECT_NE(picture.skipped[0].find("swept r2-s6"), std::string::npos) << picture.skipped[0];
  EXPECT_NE(picture.skipped[0].find("lwr9"), std::string::npos);
  EXPECT_NE(picture.skipped[1].find("swept r2-s7"), std::string::npos) << picture.skipped[1];
  EXPECT_NE(picture.skipped[1].find("lwr_joint_1"), std::string::npos);
  const g::ExportNode* here = nullptr;
  const g::ExportNode* there = nullptr;
  for (const auto& n : picture.nodes) {
    if (n.name == "swept r2-s4") here = &n;
    if (n.name == "swept r2-s5") there = &n;
    EXPECT_NE(n.name, "swept r2-s8");
  }
  ASSERT_NE(here, nullptr);
  ASSERT_NE(there, nullptr);
  EXPECT_EQ(here->role, g::Role::kSwept);
  // Within the arm's reach (< 1 m) of where each motion happens.
  EXPECT_LT((here->set.world_aabb().center().head<2>() - Eigen::Vector2d(-1.0, 2.0)).norm(), 1.0);
  EXPECT_LT((there->set.world_aabb().center().head<2>() - Eigen::Vector2d(5.0, 5.0)).norm(), 1.0);
}

}  // namespace
}  // namespace kvp::server::core
