#include "geometry/motion/arm_planner.h"

#include <fmt/format.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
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

Result<void> check_options(const PlanOptions& options) {
  if (!(options.time_limit > 0.0) || !(options.max_check_step > 0.0) ||
      !(options.simplify_time_limit >= 0.0) || !(options.range >= 0.0)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "plan options: time_limit and max_check_step must be > 0, "
                      "simplify_time_limit and range >= 0");
  }
  return {};
}

}  // namespace

Result<ArmPlan> plan_arm_path(const KinematicChain& chain, const Eigen::VectorXd& q_start,
                              const Eigen::VectorXd& q_goal, const ConfigurationValidity& validity,
                              const PlanOptions& options) {
  const RobotModel& model = chain.model();
  if (auto ok = model.check_configuration(q_start); !ok) {
    return make_error(ok.error().code, fmt::format("plan start: {}", ok.error().message));
  }
  if (auto ok = model.check_configuration(q_goal); !ok) {
    return make_error(ok.error().code, fmt::format("plan goal: {}", ok.error().message));
  }
  if (auto ok = check_options(options); !ok) return std::unexpected(ok.error());
  route_ompl_messages();
  const int n = chain.dof();
  if (n == 0) {
    return make_error(ErrorCode::kInvalidArgument, "plan: the chain has no movable joints");
  }

  ArmPlan plan;
  std::atomic<std::uint64_t> checks{0};
  Eigen::VectorXd goal = q_start;
  chain.insert(chain.extract(q_goal), goal);
  auto full_valid = [&](const Eigen::VectorXd& q) {
    checks.fetch_add(1, std::memory_order_relaxed);
    return validity.is_valid(q);
  };
  // Checked here rather than by OMPL: a clear status without starting a planner.
  if (!full_valid(q_start)) {
    plan.status = PlanStatus::kInvalidStart;
    plan.validity_checks = checks.load();
    return plan;
  }
  if (!full_valid(goal)) {
    plan.status = PlanStatus::kInvalidGoal;
    plan.validity_checks = checks.load();
    return plan;
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  const Eigen::VectorXd lo = chain.lower_limits();
  const Eigen::VectorXd hi = chain.upper_limits();
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, std::isfinite(lo[i]) ? lo[i] : -std::numbers::pi);
    bounds.setHigh(i, std::isfinite(hi[i]) ? hi[i] : std::numbers::pi);
    // OMPL rejects empty intervals; a joint locked by equal limits gets a sliver.
    if (bounds.high[i] <= bounds.low[i]) bounds.high[i] = bounds.low[i] + 1e-9;
  }
  space->setBounds(bounds);
  detail::seed_sampler(*space, options.seed);

  og::SimpleSetup setup(space);
  auto to_full = [&chain, &q_start, n](const ob::State* state) {
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    Eigen::VectorXd q = q_start;
    chain.insert(Eigen::Map<const Eigen::VectorXd>(values, n), q);
    return q;
  };
  setup.setStateValidityChecker([&](const ob::State* state) {
    return space->satisfiesBounds(state) && full_valid(to_full(state));
  });
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      std::min(1.0, options.max_check_step / space->getMaximumExtent()));

  ob::ScopedState<> start(space), target(space);
  const Eigen::VectorXd x0 = chain.extract(q_start);
  const Eigen::VectorXd x1 = chain.extract(goal);
  for (int i = 0; i < n; ++i) {
    start[i] = x0[i];
    target[i] = x1[i];
  }
  setup.setStartAndGoalStates(start, target);
  // Before setup(): SimpleSetup::setup() without a planner picks OMPL's default for the space
  // (LBKPIECE1 here, with an info line per plan) instead of the configured one.
  setup.setPlanner(detail::make_planner(setup.getSpaceInformation(), options));
  if (options.try_direct) {
    // Most motions between open configurations are straight: no search, no randomness.
    setup.setup();
    if (setup.getSpaceInformation()->checkMotion(start.get(), target.get())) {
      plan.status = PlanStatus::kSolved;
      plan.path = {q_start, goal};
      plan.waypoints_before_simplification = 2;
      plan.planner_checks = plan.validity_checks = checks.load();
      return plan;
    }
  }

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status =
      setup.solve(detail::make_termination(options.time_limit, options.cancel));
  const auto t1 = std::chrono::steady_clock::now();
  plan.planning_time = std::chrono::duration<double>(t1 - t0).count();
  plan.status = detail::to_status(status, setup.haveExactSolutionPath(), options.cancel);
  plan.planner_checks = checks.load();
  if (plan.status == PlanStatus::kSolved) {
    plan.waypoints_before_simplification = setup.getSolutionPath().getStateCount();
    if (options.simplify && options.simplify_time_limit > 0.0) {
      detail::shortcut(setup.getSpaceInformation(), setup.getSolutionPath(),
                       detail::make_termination(options.simplify_time_limit, options.cancel));
      plan.simplify_time =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    og::PathGeometric& path = setup.getSolutionPath();
    plan.path.reserve(path.getStateCount());
    for (const ob::State* state : path.getStates()) plan.path.push_back(to_full(state));
    // OMPL's path ends at the goal state it was given; keep the caller's exact values.
    plan.path.front() = q_start;
    plan.path.back() = goal;
  }
  plan.validity_checks = checks.load();
  return plan;
}

}  // namespace kvp::geometry
