#include "geometry/motion/inverse_kinematics.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <random>

namespace kvp::geometry {
namespace {

// Residuals: tool position error (m), then weighted direction errors: the z axis for the
// approach target, the x and z axes for a full pose (y follows from them). Direction residuals
// are differences of unit vectors rather than a rotation log, so their derivative is exact and
// cheap: d(R e)/dq_i = omega_i x (R e).
class ToolCost final : public ceres::CostFunction {
 public:
  ToolCost(const KinematicChain& chain, const IkTarget& target, const Eigen::VectorXd& q_full,
           double weight)
      : chain_(chain), target_(target), q_full_(q_full), weight_(weight) {
    set_num_residuals(residual_count(target.kind));
    mutable_parameter_block_sizes()->push_back(chain.dof());
  }

  static int residual_count(IkTarget::Kind kind) {
    switch (kind) {
      case IkTarget::Kind::kPosition:
        return 3;
      case IkTarget::Kind::kPositionApproach:
        return 6;
      case IkTarget::Kind::kPose:
        return 9;
    }
    return 3;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = chain_.dof();
    Eigen::VectorXd q = q_full_;
    chain_.insert(Eigen::Map<const Eigen::VectorXd>(parameters[0], n), q);
    Eigen::MatrixXd J;
    const Pose X = chain_.tip_pose_and_jacobian(q, J);
    Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
    r.head<3>() = X.translation() - target_.X_BT.translation();
    const Eigen::Vector3d z = X.linear().col(2);
    const Eigen::Vector3d x = X.linear().col(0);
    if (target_.kind != IkTarget::Kind::kPosition) {
      r.segment<3>(3) = weight_ * (z - target_.X_BT.linear().col(2));
    }
    if (target_.kind == IkTarget::Kind::kPose) {
      r.segment<3>(6) = weight_ * (x - target_.X_BT.linear().col(0));
    }
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> D(
          jacobians[0], num_residuals(), n);
      D.topRows<3>() = J.bottomRows<3>();
      for (int c = 0; c < n; ++c) {
        const Eigen::Vector3d w = J.block<3, 1>(0, c);
        if (target_.kind != IkTarget::Kind::kPosition) {
          D.block<3, 1>(3, c) = weight_ * w.cross(z);
        }
        if (target_.kind == IkTarget::Kind::kPose) {
          D.block<3, 1>(6, c) = weight_ * w.cross(x);
        }
      }
    }
    return true;
  }

 private:
  const KinematicChain& chain_;
  const IkTarget& target_;
  const Eigen::VectorXd& q_full_;
  double weight_;
};

struct Errors {
  double position = 0.0;
  double angle = 0.0;
};

Errors tool_errors(const Pose& X, const IkTarget& target) {
  Errors e;
  e.position = (X.translation() - target.X_BT.translation()).norm();
  switch (target.kind) {
    case IkTarget::Kind::kPosition:
      break;
    case IkTarget::Kind::kPositionApproach: {
      const double c = X.linear().col(2).dot(target.X_BT.linear().col(2));
      e.angle = std::acos(std::clamp(c, -1.0, 1.0));
      break;
    }
    case IkTarget::Kind::kPose:
      e.angle = Eigen::AngleAxisd(target.X_BT.linear().transpose() * X.linear()).angle();
      break;
  }
  return e;
}

}  // namespace

std::string_view to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved:
      return "solved";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kInCollision:
      return "in collision";
  }
  return "unknown";
}

IkTarget IkTarget::position(const Eigen::Vector3d& p_BT) {
  IkTarget t;
  t.kind = Kind::kPosition;
  t.X_BT.translation() = p_BT;
  return t;
}

IkTarget IkTarget::position_approach(const Eigen::Vector3d& p_BT,
                                     const Eigen::Vector3d& approach_B) {
  IkTarget t;
  t.kind = Kind::kPositionApproach;
  t.X_BT.translation() = p_BT;
  // Only the z column matters; complete it to a rotation so the pose stays valid.
  const Eigen::Vector3d z = approach_B.normalized();
  t.X_BT.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix();
  if (approach_B.norm() == 0.0) t.X_BT.linear().setConstant(std::nan(""));
  return t;
}

IkTarget IkTarget::pose(const Pose& X_BT) {
  IkTarget t;
  t.kind = Kind::kPose;
  t.X_BT = X_BT;
  return t;
}

Result<IkResult> solve_ik(const KinematicChain& chain, const IkTarget& target,
                          const Eigen::VectorXd& q_seed, const IkOptions& options,
                          const ConfigurationValidity* validity) {
  const RobotModel& model = chain.model();
  if (auto ok = model.check_configuration(q_seed); !ok) {
    return make_error(ok.error().code, fmt::format("solve_ik seed: {}", ok.error().message));
  }
  if (!target.X_BT.matrix().allFinite()) {
    return make_error(ErrorCode::kNonFinite,
                      "solve_ik: target pose is not finite (or the approach vector is zero)");
  }
  if (options.max_seeds < 1 || options.max_iterations < 1 || !(options.position_tolerance > 0) ||
      !(options.angle_tolerance > 0) || !(options.orientation_weight > 0)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "solve_ik: options need max_seeds, max_iterations >= 1 and positive "
                      "tolerances and weight");
  }
  const int n = chain.dof();
  const Eigen::VectorXd lo = chain.lower_limits();
  const Eigen::VectorXd hi = chain.upper_limits();
  std::mt19937_64 rng(options.rng_seed);

  IkResult result;
  result.q = q_seed;
  double best_cost = std::numeric_limits<double>::infinity();
  bool any_converged = false;

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;
  // Success is judged by the tool error afterwards; a relative cost change below 1e-8 ends a
  // seed stuck in a local minimum early (halved the 90th percentile of IK calls, Katana).
  solver_options.function_tolerance = 1e-8;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-12;

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;

  for (int attempt = 0; attempt < options.max_seeds; ++attempt) {
    Eigen::VectorXd x = chain.extract(q_seed);
    if (attempt > 0) {
      for (int i = 0; i < n; ++i) {
        const double a = std::isfinite(lo[i]) ? lo[i] : -std::numbers::pi;
        const double b = std::isfinite(hi[i]) ? hi[i] : std::numbers::pi;
        x[i] = std::uniform_real_distribution<double>(a, b)(rng);
      }
    }
    ToolCost cost(chain, target, q_seed, options.orientation_weight);
    ceres::Problem problem(problem_options);
    problem.AddResidualBlock(&cost, nullptr, x.data());
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(lo[i])) problem.SetParameterLowerBound(x.data(), i, lo[i]);
      if (std::isfinite(hi[i])) problem.SetParameterUpperBound(x.data(), i, hi[i]);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    ++result.seeds_tried;
    result.iterations += static_cast<int>(summary.iterations.size());

    Eigen::VectorXd q = q_seed;
    chain.insert(x.cwiseMax(lo).cwiseMin(hi), q);
    const Errors errors = tool_errors(chain.tip_pose(q), target);
    const bool converged =
        errors.position <= options.position_tolerance && errors.angle <= options.angle_tolerance;
    if (converged) {
      any_converged = true;
      if (validity == nullptr || validity->is_valid(q)) {
        result.status = IkStatus::kSolved;
        result.q = q;
        result.position_error = errors.position;
        result.angle_error = errors.angle;
        return result;
      }
      ++result.collision_rejections;
    }
    if (summary.final_cost < best_cost) {
      best_cost = summary.final_cost;
      result.q = q;
      result.position_error = errors.position;
      result.angle_error = errors.angle;
    }
  }
  result.status = any_converged ? IkStatus::kInCollision : IkStatus::kUnreachable;
  return result;
}

}  // namespace kvp::geometry
