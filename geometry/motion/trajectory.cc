#include "geometry/motion/trajectory.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kvp::geometry {

Result<Trajectory> time_parameterize(const std::vector<Eigen::VectorXd>& path,
                                     const Eigen::VectorXd& max_velocity,
                                     const Eigen::VectorXd& max_acceleration,
                                     const TimingOptions& options) {
  if (path.empty()) {
    return make_error(ErrorCode::kInvalidArgument, "time_parameterize: empty path");
  }
  if (!(options.velocity_scale > 0.0 && options.velocity_scale <= 1.0) ||
      !(options.acceleration_scale > 0.0 && options.acceleration_scale <= 1.0)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "time_parameterize: velocity and acceleration scales must be in (0, 1]");
  }
  const Eigen::Index n = path.front().size();
  if (max_velocity.size() != n || max_acceleration.size() != n) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("time_parameterize: limits have {} and {} entries, waypoints {}",
                                  max_velocity.size(), max_acceleration.size(), n));
  }
  Trajectory trajectory;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != n || !path[i].allFinite()) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("time_parameterize: waypoint {} has the wrong size or is "
                                    "not finite",
                                    i));
    }
    if (!trajectory.waypoints_.empty() && trajectory.waypoints_.back() == path[i]) continue;
    trajectory.waypoints_.push_back(path[i]);
  }
  double t = 0.0;
  for (size_t i = 0; i + 1 < trajectory.waypoints_.size(); ++i) {
    const Eigen::VectorXd dq = trajectory.waypoints_[i + 1] - trajectory.waypoints_[i];
    // Limits of s: |dq_j| * sdot <= v_j and |dq_j| * sddot <= a_j for every moving joint.
    double v = std::numeric_limits<double>::infinity();
    double a = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d = std::abs(dq[j]);
      if (d == 0.0) continue;
      const double vj = max_velocity[j] * options.velocity_scale;
      const double aj = max_acceleration[j] * options.acceleration_scale;
      if (!(vj > 0.0) || !(aj > 0.0) || !std::isfinite(vj) || !std::isfinite(aj)) {
        return make_error(ErrorCode::kInvalidArgument,
                          fmt::format("time_parameterize: joint {} moves but its limits "
                                      "(velocity {}, acceleration {}) are not finite and > 0",
                                      j, max_velocity[j], max_acceleration[j]));
      }
      v = std::min(v, vj / d);
      a = std::min(a, aj / d);
    }
    Trajectory::Segment segment;
    segment.from = static_cast<int>(i);
    segment.t_start = t;
    segment.s_accel = a;
    if (v * v / a >= 1.0) {
      // Triangular: accelerate over half the segment, decelerate over the other half.
      segment.t_ramp = std::sqrt(1.0 / a);
      segment.s_peak = a * segment.t_ramp;
      t += 2.0 * segment.t_ramp;
    } else {
      segment.t_ramp = v / a;
      segment.s_peak = v;
      t += 2.0 * segment.t_ramp + (1.0 - v * v / a) / v;
    }
    segment.t_end = t;
    trajectory.segments_.push_back(segment);
  }
  return trajectory;
}

Result<Trajectory> time_parameterize(const RobotModel& model,
                                     const std::vector<Eigen::VectorXd>& path,
                                     const TimingOptions& options) {
  for (size_t i = 0; i < path.size(); ++i) {
    if (auto ok = model.check_configuration(path[i], 1e-6); !ok) {
      return make_error(ok.error().code,
                        fmt::format("time_parameterize: waypoint {}: {}", i, ok.error().message));
    }
  }
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& joint = model.joint(model.movable_joints()[k]);
    if (joint.limits.has_acceleration) continue;
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      if (path[i][k] != path[i + 1][k]) {
        return make_error(ErrorCode::kInvalidArgument,
                          fmt::format("time_parameterize: joint '{}' moves but has no "
                                      "acceleration limit",
                                      joint.name));
      }
    }
  }
  return time_parameterize(path, model.max_velocities(), model.max_accelerations(), options);
}

std::vector<double> Trajectory::waypoint_times() const {
  std::vector<double> times{0.0};
  for (const Segment& s : segments_) times.push_back(s.t_end);
  if (waypoints_.empty()) times.clear();
  return times;
}

TrajectorySample Trajectory::sample(double t) const {
  TrajectorySample out;
  const Eigen::Index n = waypoints_.empty() ? 0 : waypoints_.front().size();
  out.qd = Eigen::VectorXd::Zero(n);
  out.qdd = Eigen::VectorXd::Zero(n);
  if (segments_.empty()) {
    out.t = 0.0;
    out.q = waypoints_.empty() ? Eigen::VectorXd() : waypoints_.front();
    return out;
  }
  out.t = std::clamp(t, 0.0, duration());
  auto it = std::upper_bound(segments_.begin(), segments_.end(), out.t,
                             [](double value, const Segment& s) { return value < s.t_end; });
  if (it == segments_.end()) {
    out.q = waypoints_.back();
    return out;
  }
  const Segment& seg = *it;
  const double tau = out.t - seg.t_start;
  const double T = seg.t_end - seg.t_start;
  double s = 0.0, sd = 0.0, sdd = 0.0;
  if (tau < seg.t_ramp) {
    s = 0.5 * seg.s_accel * tau * tau;
    sd = seg.s_accel * tau;
    sdd = seg.s_accel;
  } else if (tau <= T - seg.t_ramp) {
    s = 0.5 * seg.s_accel * seg.t_ramp * seg.t_ramp + seg.s_peak * (tau - seg.t_ramp);
    sd = seg.s_peak;
  } else {
    const double r = T - tau;
    s = 1.0 - 0.5 * seg.s_accel * r * r;
    sd = seg.s_accel * r;
    sdd = -seg.s_accel;
  }
  const Eigen::VectorXd& q0 = waypoints_[seg.from];
  const Eigen::VectorXd dq = waypoints_[seg.from + 1] - q0;
  out.q = q0 + std::clamp(s, 0.0, 1.0) * dq;
  out.qd = sd * dq;
  out.qdd = sdd * dq;
  return out;
}

std::vector<TrajectorySample> Trajectory::sample_at_rate(double rate_hz) const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("Trajectory::sample_at_rate: rate must be finite and > 0");
  }
  std::vector<TrajectorySample> samples;
  const double T = duration();
  const auto count = static_cast<long>(std::floor(T * rate_hz));
  samples.reserve(count + 2);
  for (long k = 0; k <= count; ++k) samples.push_back(sample(k / rate_hz));
  if (samples.back().t < T) samples.push_back(sample(T));
  return samples;
}

}  // namespace kvp::geometry
