#pragma once
/// @file
/// The motion a plan step carries: the codec of the payload string GeometricOracle attaches to
/// isReachableLocation (and so, through the planning core, to the moveCloseTo step).
///
/// Text form (one line, space-separated tokens, no newline):
///
///   motion 1 base <x> <y> <yaw>
///          [basetraj <k> (<t> <x> <y> <yaw>){k}]
///          [joints <n> <name>{n} arm <m> (<t> <q_1> ... <q_n>){m}]
///
/// Numbers are written in the shortest form that reads back to the same double (exact round
/// trip). Frames and units: the base pose is the SE(2) pose X_WB of the robot's base link in
/// the world frame (x, y in m, yaw in rad); arm points are joint positions (rad, m for
/// prismatic joints) of `joint_names`, at times t (s) from the start of the motion, strictly
/// increasing, sampled from a trajectory that respects the model's velocity and acceleration
/// limits. Thread safety: pure functions.

#include <expected>
#include <string>
#include <string_view>
#include <vector>

namespace kvp::server::core {

/// An SE(2) pose in the world frame: m, m, rad.
struct Se2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  bool operator==(const Se2&) const = default;
};

/// A sample of a trajectory: time from the start (s) and positions (one per joint or, for the
/// base, x y yaw).
struct TimedPoint {
  double t = 0.0;
  std::vector<double> q;
  bool operator==(const TimedPoint&) const = default;
};

struct MotionPayload {
  Se2 base_goal;                         ///< where the base stands for the step
  std::vector<TimedPoint> base;          ///< optional base trajectory (q = x, y, yaw), may be empty
  std::vector<std::string> joint_names;  ///< arm joints, in the order of each point's q
  std::vector<TimedPoint> arm;           ///< the arm's trajectory; empty when the arm stays
  bool operator==(const MotionPayload&) const = default;
};

/// The payload string. Joint names must be non-empty and free of whitespace (URDF names
/// are); the encoder does not check the trajectory, decode_motion does.
std::string encode_motion(const MotionPayload& motion);

/// Parses encode_motion's form. Errors name what is wrong: another format or version, a missing
/// or non-numeric token, a count that does not match, a point of the wrong size, non-finite
/// values, times not strictly increasing, trailing tokens.
std::expected<MotionPayload, std::string> decode_motion(std::string_view text);

/// True when `text` looks like an encoded motion (starts with "motion "), e.g. to pick it out
/// of a step's payloads.
bool is_motion_payload(std::string_view text);

}  // namespace kvp::server::core
