// Time parameterisation of a joint-space path under velocity and acceleration limits.
//
// Profile (stated, deliberately simple): the robot stops at every waypoint, and each segment
// between two waypoints is a straight line in joint space, q(t) = q_i + s(t) (q_{i+1} - q_i),
// with s following a trapezoidal (or, for short segments, triangular) velocity profile from
// rest to rest. The profile of s is the fastest one for which every joint respects its
// velocity and acceleration limits, so all joints start and finish the segment together
// (synchronised) and the trajectory passes exactly through the planned, collision-checked
// segments. Not time-optimal across waypoints (no blending).
//
// Units: s, rad (m), rad/s (m/s), rad/s^2 (m/s^2). Thread safety: a Trajectory is an immutable
// value.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/error.h"
#include "geometry/motion/robot_model.h"

namespace kvp::geometry {

struct TrajectorySample {
  double t = 0.0;       ///< s from the start
  Eigen::VectorXd q;    ///< position
  Eigen::VectorXd qd;   ///< velocity
  Eigen::VectorXd qdd;  ///< acceleration
};

struct TimingOptions {
  double velocity_scale = 1.0;      ///< in (0, 1]: fraction of the velocity limits used
  double acceleration_scale = 1.0;  ///< in (0, 1]: fraction of the acceleration limits used
};

class Trajectory {
 public:
  double duration() const { return segments_.empty() ? 0.0 : segments_.back().t_end; }
  /// Waypoints kept (consecutive duplicates dropped), start to goal.
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  /// Time at which each waypoint is reached (same size as waypoints()).
  std::vector<double> waypoint_times() const;
  /// State at time t, clamped into [0, duration()].
  TrajectorySample sample(double t) const;
  /// Samples at t = 0, 1/rate, 2/rate, ... and always the final time; rate in Hz (> 0).
  /// Precondition: rate_hz > 0 (throws std::invalid_argument).
  std::vector<TrajectorySample> sample_at_rate(double rate_hz) const;

 private:
  friend Result<Trajectory> time_parameterize(const std::vector<Eigen::VectorXd>&,
                                              const Eigen::VectorXd&, const Eigen::VectorXd&,
                                              const TimingOptions&);
  struct Segment {
    double t_start = 0.0;
    double t_end = 0.0;
    double t_ramp = 0.0;   // duration of the acceleration (and of the deceleration) phase
    double s_accel = 0.0;  // acceleration of s during the ramps, 1/s^2
    double s_peak = 0.0;   // peak velocity of s, 1/s
    int from = 0;          // index of the start waypoint
  };
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<Segment> segments_;
};

/// Errors: fewer than one waypoint, waypoints of differing size or non-finite, limits of the
/// wrong size or not > 0 for a joint that moves (a joint that never moves may have an infinite
/// or zero acceleration limit), scales outside (0, 1]. A single waypoint gives a zero-length
/// trajectory.
Result<Trajectory> time_parameterize(const std::vector<Eigen::VectorXd>& path,
                                     const Eigen::VectorXd& max_velocity,
                                     const Eigen::VectorXd& max_acceleration,
                                     const TimingOptions& options = {});

/// With the model's limits; a joint that moves but has no acceleration limit is an error
/// naming the joint.
Result<Trajectory> time_parameterize(const RobotModel& model,
                                     const std::vector<Eigen::VectorXd>& path,
                                     const TimingOptions& options = {});

}  // namespace kvp::geometry
