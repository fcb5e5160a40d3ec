#pragma once
/// @file
/// GeometricOracle: the mobile-manipulation externs answered by geometry (issue 5, item 5).
///
///  - isReachableLocation(l): some standoff base pose before l (a few candidates around the
///    location's approach direction) is free of the scene, and from it the arm has a
///    collision-free IK solution for a grasp at l (tool at the block centre, approach from
///    straight down to 30 degrees below horizontal, several candidate directions).
///  - isVisible(o, l): o's box at l is inside the camera's viewing cone (camera_optical_frame
///    of the robot standing at a candidate base pose before l) and not occluded by the tables or
///    other blocks (at least `min_visible_fraction` of the lines of sight free). The arm is
///    assumed parked out of view (it is not an occluder).
///  - isFreeVolume(o, l): o's box at l (shrunk by 1 mm, so resting contact does not count)
///    collides with no table and no placed block other than o, and is supported: a thin slab
///    just under it touches a table or a block.
/// The scene is the knowledge state's: a block is at its known getObjectLocation unless it is
/// known to be inHand (StackingWorld). footprint() declares exactly getObjectLocation(b) and
/// inHand(b) of the blocks that can ever be near l (their candidate locations within the
/// query's radius), so the planner's ExternCache reuses results across states that differ
/// elsewhere.
///
/// Payload of isReachableLocation (extern*, carried by the plan step): encode_motion() of the
/// first solution found (motion_payload.h): the base pose X_WB and, with plan_motions, the arm's
/// time-parameterised trajectory from the folded arm (`park`) to the grasp configuration (tool
/// at the block centre), planned by plan_arm_motion (direct motion first, then RRTConnect, per
/// call seeded) and accepted only when the conservative swept-volume check passes; without
/// plan_motions, the grasp configuration alone as one point at t = 0. When false: a short reason.
/// Holding a block (carry_held_object), the block moves with the tool frame in every check and
/// the motion ends at the pre-place pose (place_retreat back along the approach, place_lift up).
///
/// IK: the kinematic solutions of each (location, base candidate, approach, seed) are cached in
/// the oracle (they depend on geometry only); a state only decides which of them is free of its
/// scene, so the answer still depends only on the footprint. `ik_calls` counts Ceres solves.
///
/// Thread safety: one oracle per planning request (ExternOracle contract); the shared robot
/// (GeometricRobot) is immutable and may be shared by oracles on several threads.

#include <Eigen/Core>
#include <chrono>
#include <expected>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/motion/inverse_kinematics.h"
#include "geometry/motion/kinematics.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/robot_geometry.h"
#include "geometry/motion/robot_model.h"
#include "geometry/view.h"
#include "knowledge/extern_oracle.h"
#include "server/core/geometric_world.h"
#include "server/core/motion_payload.h"

namespace kvp::server::core {

/// The robot: model, collision geometry, arm and camera chains. Immutable; shareable.
struct GeometricRobot {
  std::unique_ptr<geometry::RobotModel> model;  // heap: the others refer to it
  std::unique_ptr<geometry::RobotGeometry> geometry;
  std::unique_ptr<geometry::KinematicChain> arm;
  std::unique_ptr<geometry::KinematicChain> camera;
  Eigen::VectorXd park;                    ///< arm folded (IK seed and perception posture)
  std::vector<std::string> gripper_links;  ///< links allowed to touch a held object

  /// Loads deploy/models/katana_robotino.urdf (or another model with chains arm and camera).
  static std::expected<std::shared_ptr<const GeometricRobot>, std::string> load(
      const std::string& urdf_path);
};

struct GeometricOracleOptions {
  double standoff =
      0.50;  ///< m, base centre to location, horizontally (the scenario's moveCloseTo)
  std::vector<double> base_yaw_offsets = {0.0, 0.35, -0.35};  ///< rad, around the approach
  /// Approach angles below horizontal (rad), tried in order.
  std::vector<double> approach_pitches = {1.5707963267948966, 1.0471975511965976,
                                          0.7853981633974483, 0.5235987755982988, 0.0};
  int ik_seeds = 4;  ///< per approach: the folded arm, then fixed uniform restarts
  double min_visible_fraction = 0.5;
  /// Base distances (m) tried for perception: farther poses see higher stacks.
  std::vector<double> view_standoffs = {0.40, 0.70, 1.00};
  /// The URDF gives no intrinsics: a webcam-like lens (vertical fov 1.0 rad, 57 degrees). With
  /// the mast camera (0.61 m) pitched 0.45 rad down it sees from the 0.10 m platform at 0.4 m
  /// to a 12-block stack's top from 1.0 m (a 0.8 rad lens misses the top of 11 and 12 blocks).
  geometry::CameraModel camera{
      .fov_y = 1.0, .aspect = 4.0 / 3.0, .near_distance = 0.1, .far_distance = 3.0};
  /// m: blocks farther from l than this cannot touch the robot (standoff 0.5 + 0.79 m, the
  /// farthest robot point from the base centre, + a block's half diagonal).
  double near_radius = 1.35;
  /// Also plan the arm's motion (plan_arm_motion: path, conservative swept check, timing) from
  /// the folded arm to each collision-free IK solution of isReachableLocation; a solution
  /// without a swept-checked motion is rejected. Deterministic (per-call planner seed).
  bool plan_motions = true;
  /// A block known to be in the hand moves with the tool frame (1 mm shrunk, axis-aligned with
  /// the tool frame) in every check of isReachableLocation, and the arm's goal is then the
  /// pre-place pose: `place_retreat` m back along the approach and `place_lift` m up (the last
  /// straight move onto the support is the drivers' guarded move). The footprint then includes
  /// every inHand atom.
  bool carry_held_object = true;
  double place_retreat = 0.03;
  double place_lift = 0.01;
  double path_time_limit = 0.2;      ///< s per path planning call
  double trajectory_rate_hz = 10.0;  ///< payload samples of the arm trajectory (and its end)
};

/// Call counts and durations (s). Per oracle, not thread safe (one oracle per request).
struct GeometricOracleStats {
  long evaluations = 0;
  long ik_calls = 0;
  std::vector<double> ik_times;
  long path_calls = 0;  ///< arm path planning calls (with plan_motions)
  std::vector<double> path_times;
  long ik_cache_hits = 0;     ///< kinematic IK solutions reused from an earlier evaluation
  long swept_checks = 0;      ///< motions swept-checked (with plan_motions)
  long swept_certified = 0;   ///< of which proven by the clearance bound (no hulls needed)
  double swept_time = 0;      ///< s, of the path calls' time
  long collision_checks = 0;  ///< robot configurations + set-vs-scene queries
  long visibility_queries = 0;
  double total_time = 0;  ///< s spent in evaluate()
  double ik_time() const;
  double path_time() const;
};

class GeometricOracle : public knowledge::ExternOracle {
 public:
  /// The world must outlive the oracle.
  GeometricOracle(std::shared_ptr<const GeometricRobot> robot, const StackingWorld& world,
                  GeometricOracleOptions options = {});

  std::optional<knowledge::StateFootprint> footprint(const knowledge::Task& task,
                                                     knowledge::ExternAtomId e) const override;
  knowledge::ExternResult evaluate(const knowledge::Task& task, knowledge::ExternAtomId e,
                                   const knowledge::KnowledgeState& s) override;

  const GeometricOracleStats& stats() const { return stats_; }

 private:
  knowledge::ExternResult reachable(knowledge::ObjectId l, const knowledge::KnowledgeState& s);
  knowledge::ExternResult visible(knowledge::ObjectId o, knowledge::ObjectId l,
                                  const knowledge::KnowledgeState& s);
  knowledge::ExternResult free_volume(knowledge::ObjectId o, knowledge::ObjectId l,
                                      const knowledge::KnowledgeState& s);
  std::vector<geometry::Pose> base_candidates(knowledge::ObjectId l, double standoff) const;
  struct IkKey {
    knowledge::ObjectId location;
    int base;
    int approach;
    bool pre_place = false;  // the target backed off by place_retreat (holding a block)
    auto operator<=>(const IkKey&) const = default;
  };
  struct IkSlot {
    bool computed = false;
    std::optional<Eigen::VectorXd> q;
  };
  Eigen::VectorXd ik_seed(int i) const;
  const std::optional<Eigen::VectorXd>& kinematic_solution(const IkKey& key, int seed,
                                                           const geometry::IkTarget& target);
  std::vector<double> arm_values(const Eigen::VectorXd& q) const;
  std::optional<std::vector<TimedPoint>> arm_motion(const geometry::RobotCollisionChecker& checker,
                                                    const Eigen::VectorXd& q_goal);

  std::shared_ptr<const GeometricRobot> robot_;
  const StackingWorld* world_;
  GeometricOracleOptions options_;
  GeometricOracleStats stats_;
  std::map<IkKey, std::vector<IkSlot>> ik_cache_;
};

/// A GeometricOracle that owns its StackingWorld, for a per-request oracle factory (e.g. a
/// PlanningCore hook). Errors: those of StackingWorld::create.
std::expected<std::unique_ptr<knowledge::ExternOracle>, std::string> make_stacking_oracle(
    std::shared_ptr<const GeometricRobot> robot, const knowledge::Task& task,
    const knowledge::ast::Problem& problem, const WorldLayoutOptions& layout = {},
    GeometricOracleOptions options = {});

}  // namespace kvp::server::core
