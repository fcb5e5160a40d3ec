#include "geometry/motion/base_planner.h"

#include <fmt/format.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "geometry/motion/ompl_logging.h"
#include "geometry/motion/ompl_support.h"

namespace kvp::geometry {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

bool inside(const Se2Pose& p, const Workspace2d& w) {
  return p.x >= w.min_x && p.x <= w.max_x && p.y >= w.min_y && p.y <= w.max_y;
}

}  // namespace

Pose to_pose(const Se2Pose& pose) {
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  X.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

std::vector<Eigen::VectorXd> to_vectors(const std::vector<Se2Pose>& path) {
  std::vector<Eigen::VectorXd> out;
  out.reserve(path.size());
  double yaw = 0.0;
  for (size_t i = 0; i < path.size(); ++i) {
    yaw = i == 0 ? path[i].yaw
                 : yaw + std::remainder(path[i].yaw - path[i - 1].yaw, 2.0 * std::numbers::pi);
    out.push_back(Eigen::Vector3d(path[i].x, path[i].y, yaw));
  }
  return out;
}

Result<BasePlan> plan_base_path(const Se2Pose& start, const Se2Pose& goal,
                                const Workspace2d& workspace, const BasePoseValidity& validity,
                                const PlanOptions& options) {
  for (const Se2Pose* p : {&start, &goal}) {
    if (!std::isfinite(p->x) || !std::isfinite(p->y) || !std::isfinite(p->yaw)) {
      return make_error(ErrorCode::kNonFinite, "plan_base_path: pose is not finite");
    }
  }
  if (!(workspace.max_x > workspace.min_x) || !(workspace.max_y > workspace.min_y)) {
    return make_error(ErrorCode::kInvalidArgument, "plan_base_path: empty workspace");
  }
  if (!inside(start, workspace) || !inside(goal, workspace)) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("plan_base_path: {} ({}, {}) outside the workspace",
                                  inside(start, workspace) ? "goal" : "start",
                                  inside(start, workspace) ? goal.x : start.x,
                                  inside(start, workspace) ? goal.y : start.y));
  }
  if (!(options.time_limit > 0.0) || !(options.max_check_step > 0.0) ||
      !(options.simplify_time_limit >= 0.0)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "plan options: time_limit and max_check_step must be > 0");
  }

  BasePlan plan;
  std::atomic<std::uint64_t> checks{0};
  auto valid = [&](const Se2Pose& p) {
    checks.fetch_add(1, std::memory_order_relaxed);
    return validity.is_valid(p);
  };
  if (!valid(start)) {
    plan.status = PlanStatus::kInvalidStart;
    plan.validity_checks = checks.load();
    return plan;
  }
  if (!valid(goal)) {
    plan.status = PlanStatus::kInvalidGoal;
    plan.validity_checks = checks.load();
    return plan;
  }

  route_ompl_messages();
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, workspace.min_x);
  bounds.setHigh(0, workspace.max_x);
  bounds.setLow(1, workspace.min_y);
  bounds.setHigh(1, workspace.max_y);
  space->setBounds(bounds);
  detail::seed_sampler(*space, options.seed);

  og::SimpleSetup setup(space);
  auto to_se2 = [](const ob::State* state) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    return Se2Pose{s->getX(), s->getY(), s->getYaw()};
  };
  setup.setStateValidityChecker([&](const ob::State* state) {
    return space->satisfiesBounds(state) && valid(to_se2(state));
  });
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      std::min(1.0, options.max_check_step / space->getMaximumExtent()));
  ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
  s->setXY(start.x, start.y);
  s->setYaw(start.yaw);
  g->setXY(goal.x, goal.y);
  g->setYaw(goal.yaw);
  space->enforceBounds(s.get());  // normalises yaw into (-pi, pi]
  space->enforceBounds(g.get());
  setup.setStartAndGoalStates(s, g);
  setup.setPlanner(detail::make_planner(setup.getSpaceInformation(), options));

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status =
      setup.solve(detail::make_termination(options.time_limit, options.cancel));
  const auto t1 = std::chrono::steady_clock::now();
  plan.planning_time = std::chrono::duration<double>(t1 - t0).count();
  plan.status = detail::to_status(status, setup.haveExactSolutionPath(), options.cancel);
  if (plan.status == PlanStatus::kSolved) {
    if (options.simplify && options.simplify_time_limit > 0.0) {
      detail::shortcut(setup.getSpaceInformation(), setup.getSolutionPath(),
                       detail::make_termination(options.simplify_time_limit, options.cancel));
      plan.simplify_time =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    for (const ob::State* state : setup.getSolutionPath().getStates()) {
      plan.path.push_back(to_se2(state));
    }
  }
  plan.validity_checks = checks.load();
  return plan;
}

}  // namespace kvp::geometry
