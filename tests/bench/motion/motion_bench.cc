// Motion micro-benchmarks: collision-free IK and arm path planning for the Katana on its
// Robotino base among a table and boxes. Prints one table; see tests/bench/README.md (## motion).
//
// Usage: kvp_motion_bench [--quick] [--ik N] [--plans N] [--seed S] [--swept-tolerance M]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "geometry/motion/arm_motion.h"
#include "geometry/motion/arm_planner.h"
#include "geometry/motion/inverse_kinematics.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/urdf_loader.h"
#include "geometry/shapes.h"

namespace kg = kvp::geometry;

namespace {

struct Stats {
  double median = 0.0;
  double p90 = 0.0;
  double mean = 0.0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(v.size())))];
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  return s;
}

kg::ConvexSet box_at(double x, double y, double z, double hx, double hy, double hz) {
  return *kg::ConvexSet::create({*kg::make_box({hx, hy, hz})}, kg::make_translation(x, y, z));
}

int fail(const std::string& what) {
  std::fprintf(stderr, "kvp_motion_bench: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int ik_calls = 500;
  int plans = 100;
  std::uint64_t seed = 7;
  double swept_tolerance = kg::SweptCheckOptions{}.tolerance;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      ik_calls = 50;
      plans = 10;  // and plans / 5 = 2 whole motions
    } else if (!std::strcmp(argv[i], "--ik") && i + 1 < argc) {
      ik_calls = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--plans") && i + 1 < argc) {
      plans = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--swept-tolerance") && i + 1 < argc) {
      swept_tolerance = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      return fail(
          "usage: kvp_motion_bench [--quick] [--ik N] [--plans N] [--seed S] "
          "[--swept-tolerance M]");
    }
  }
  kg::quiet_ompl_logging();
  auto model = kg::load_robot_model(std::string(KVP_MODELS_DIR) + "/katana_robotino.urdf");
  if (!model) return fail(model.error().message);
  auto geometry = kg::RobotGeometry::create(*model);
  if (!geometry) return fail(geometry.error().message);
  auto chain = kg::KinematicChain::create(*model, "arm");
  if (!chain) return fail(chain.error().message);

  // A table in front of the robot with six boxes on it and a floor: 8 objects, one hull each.
  kg::Scene scene;
  const double top = 0.30;
  bool ok = bool(scene.add("floor", box_at(0, 0, -0.05, 3, 3, 0.05)));
  ok &= bool(scene.add("table", box_at(0.65, 0, top - 0.02, 0.25, 0.5, 0.02)));
  const double boxes[6][3] = {{0.55, -0.30, 0.04}, {0.70, -0.12, 0.06}, {0.52, 0.05, 0.03},
                              {0.78, 0.18, 0.05},  {0.60, 0.35, 0.04},  {0.85, -0.35, 0.07}};
  for (int b = 0; b < 6; ++b) {
    ok &= bool(
        scene.add("box" + std::to_string(b),
                  box_at(boxes[b][0], boxes[b][1], top + boxes[b][2], 0.03, 0.03, boxes[b][2])));
  }
  if (!ok) return fail("scene setup failed");
  kg::RobotCollisionChecker checker(*geometry, &scene);

  std::mt19937_64 rng(seed);
  const Eigen::VectorXd home = model->home_configuration();
  auto random_valid = [&](kg::RobotCollisionChecker& c) {
    const Eigen::VectorXd lo = chain->lower_limits(), hi = chain->upper_limits();
    for (int attempt = 0; attempt < 100000; ++attempt) {
      Eigen::VectorXd q = home, x(chain->dof());
      for (int i = 0; i < chain->dof(); ++i) {
        x[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      }
      chain->insert(x, q);
      if (c.is_valid(q)) return q;
    }
    return home;
  };

  // --- IK: targets from random collision-free configurations (reachable by construction). ---
  std::vector<double> ik_ms;
  std::vector<double> ik_checks;
  int ik_solved = 0;
  for (int k = 0; k < ik_calls; ++k) {
    const Eigen::VectorXd q = random_valid(checker);
    const kg::Pose X = chain->tip_pose(q);
    const kg::IkTarget target = kg::IkTarget::position_approach(X.translation(), X.linear().col(2));
    checker.reset_check_count();
    const auto t0 = std::chrono::steady_clock::now();
    auto result = kg::solve_ik(*chain, target, home, {}, &checker);
    const auto t1 = std::chrono::steady_clock::now();
    if (!result) return fail(result.error().message);
    ik_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    ik_checks.push_back(static_cast<double>(checker.check_count()));
    ik_solved += result->status == kg::IkStatus::kSolved;
  }

  // --- Planning between random collision-free configurations. ---
  std::vector<double> plan_ms;
  std::vector<double> plan_checks;
  std::vector<double> solve_ms;
  std::vector<double> planner_checks;
  std::vector<double> raw_waypoints;
  std::vector<double> final_waypoints;
  std::vector<double> simplify_ms;
  int plan_solved = 0;
  kg::PlanOptions options;
  options.time_limit = 1.0;
  for (int k = 0; k < plans; ++k) {
    const Eigen::VectorXd a = random_valid(checker);
    const Eigen::VectorXd b = random_valid(checker);
    const auto t0 = std::chrono::steady_clock::now();
    auto plan = kg::plan_arm_path(*chain, a, b, checker, options);
    const auto t1 = std::chrono::steady_clock::now();
    if (!plan) return fail(plan.error().message);
    plan_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    plan_checks.push_back(static_cast<double>(plan->validity_checks));
    solve_ms.push_back(plan->planning_time * 1e3);
    planner_checks.push_back(static_cast<double>(plan->planner_checks));
    raw_waypoints.push_back(static_cast<double>(plan->waypoints_before_simplification));
    final_waypoints.push_back(static_cast<double>(plan->path.size()));
    simplify_ms.push_back(plan->simplify_time * 1e3);
    plan_solved += plan->status == kg::PlanStatus::kSolved;
  }

  // --- Whole motions: plan + conservative swept check + trajectory (plan_arm_motion). ---
  std::vector<double> motion_ms;
  std::vector<double> swept_ms;
  int motion_solved = 0;
  const int motions = std::max(1, plans / 5);
  for (int k = 0; k < motions; ++k) {
    const Eigen::VectorXd a = random_valid(checker);
    const Eigen::VectorXd b = random_valid(checker);
    const auto t0 = std::chrono::steady_clock::now();
    kg::ArmMotionOptions motion_options;
    motion_options.swept.tolerance = swept_tolerance;
    auto motion = kg::plan_arm_motion(*chain, checker, a, b, motion_options);
    const auto t1 = std::chrono::steady_clock::now();
    if (!motion) return fail(motion.error().message);
    motion_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    swept_ms.push_back(motion->swept_time * 1e3);
    motion_solved += motion->status == kg::PlanStatus::kSolved;
  }

  // --- One collision check (configuration against scene and itself). ---
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 1000; ++k) qs.push_back(random_valid(checker));
  const auto c0 = std::chrono::steady_clock::now();
  int valid = 0;
  for (int rep = 0; rep < 10; ++rep) {
    for (const auto& q : qs) valid += checker.is_valid(q);
  }
  const double check_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count() /
      (10.0 * static_cast<double>(qs.size()));

  // The same configurations against the scene only, and against the robot itself only.
  auto time_checks = [&](const kg::RobotCollisionChecker& c) {
    const auto s0 = std::chrono::steady_clock::now();
    int n = 0;
    for (int rep = 0; rep < 10; ++rep) {
      for (const auto& q : qs) n += c.is_valid(q);
    }
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - s0)
               .count() /
           (10.0 * static_cast<double>(qs.size()) + 0.0 * n);
  };
  kg::RobotCollisionChecker scene_only(*geometry, &scene);
  scene_only.set_check_self(false);
  const kg::RobotCollisionChecker self_only(*geometry, nullptr);
  const double scene_us = time_checks(scene_only);
  const double self_us = time_checks(self_only);

  // --- IK for the 7-DoF arm on its table: full pose, collision-free (self and table). ---
  auto lwr = kg::load_robot_model(std::string(KVP_MODELS_DIR) + "/lwr_table.urdf");
  if (!lwr) return fail(lwr.error().message);
  auto lwr_geometry = kg::RobotGeometry::create(*lwr);
  if (!lwr_geometry) return fail(lwr_geometry.error().message);
  auto lwr_chain = kg::KinematicChain::create(*lwr, "arm");
  if (!lwr_chain) return fail(lwr_chain.error().message);
  const kg::RobotCollisionChecker lwr_checker(*lwr_geometry, nullptr);
  std::vector<double> lwr_ms;
  int lwr_solved = 0;
  const Eigen::VectorXd lwr_home = lwr->home_configuration();
  for (int k = 0; k < ik_calls; ++k) {
    Eigen::VectorXd q = lwr_home;
    const Eigen::VectorXd lo = lwr_chain->lower_limits(), hi = lwr_chain->upper_limits();
    do {
      Eigen::VectorXd x(lwr_chain->dof());
      for (int i = 0; i < lwr_chain->dof(); ++i) {
        x[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      }
      lwr_chain->insert(x, q);
    } while (!lwr_checker.is_valid(q));
    const kg::IkTarget target = kg::IkTarget::pose(lwr_chain->tip_pose(q));
    const auto t0 = std::chrono::steady_clock::now();
    auto result = kg::solve_ik(*lwr_chain, target, lwr_home, {}, &lwr_checker);
    const auto t1 = std::chrono::steady_clock::now();
    if (!result) return fail(result.error().message);
    lwr_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    lwr_solved += result->status == kg::IkStatus::kSolved;
  }

  const Stats ik = stats(ik_ms), ikc = stats(ik_checks);
  const Stats pl = stats(plan_ms), plc = stats(plan_checks);
  std::printf("motion benchmark: Katana 450-style arm on Robotino base, table + 6 boxes + floor\n");
  std::printf("%-34s %10s %10s %10s %12s\n", "call", "median", "p90", "mean", "solved");
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms %6d / %-5d\n", "IK (position+approach, coll-free)",
              ik.median, ik.p90, ik.mean, ik_solved, ik_calls);
  std::printf("%-34s %10.0f %10.0f %10.1f\n", "  collision checks per IK call", ikc.median, ikc.p90,
              ikc.mean);
  const Stats lw = stats(lwr_ms);
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms %6d / %-5d\n", "IK 7-DoF (full pose, coll-free)",
              lw.median, lw.p90, lw.mean, lwr_solved, ik_calls);
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms %6d / %-5d\n", "path planning (RRTConnect+simpl.)",
              pl.median, pl.p90, pl.mean, plan_solved, plans);
  std::printf("%-34s %10.0f %10.0f %10.1f\n", "  collision checks per plan", plc.median, plc.p90,
              plc.mean);
  const Stats pc = stats(planner_checks), rw = stats(raw_waypoints), fw = stats(final_waypoints);
  std::printf("%-34s %10.0f %10.0f %10.1f\n", "  of which by RRTConnect", pc.median, pc.p90,
              pc.mean);
  std::printf("%-34s %10.0f %10.0f %10.1f\n", "  waypoints from RRTConnect", rw.median, rw.p90,
              rw.mean);
  std::printf("%-34s %10.0f %10.0f %10.1f\n", "  waypoints after simplification", fw.median, fw.p90,
              fw.mean);
  const Stats so = stats(solve_ms), si = stats(simplify_ms);
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms\n", "  of which RRTConnect", so.median, so.p90,
              so.mean);
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms\n", "  of which simplification", si.median, si.p90,
              si.mean);
  const Stats mo = stats(motion_ms), sw = stats(swept_ms);
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms %6d / %-5d\n", "motion (plan+swept check+timing)",
              mo.median, mo.p90, mo.mean, motion_solved, motions);
  std::printf("%-34s %8.3f ms %7.3f ms %7.3f ms\n", "  of which swept-volume check", sw.median,
              sw.p90, sw.mean);
  std::printf("%-34s %8.2f us  (%d of %zu sampled configurations valid)\n",
              "one configuration check", check_us, valid / 10, qs.size());
  std::printf("%-34s %8.2f us\n", "  scene only (8 objects)", scene_us);
  std::printf("%-34s %8.2f us\n", "  self only", self_us);
  return 0;
}
