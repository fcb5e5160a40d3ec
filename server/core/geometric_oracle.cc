#include "server/core/geometric_oracle.h"

#include <cmath>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "geometry/motion/arm_motion.h"
#include "geometry/motion/arm_planner.h"
#include "geometry/motion/base_planner.h"
#include "geometry/motion/inverse_kinematics.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/motion/urdf_loader.h"
#include "geometry/shapes.h"

namespace kvp::server::core {

namespace k = kvp::knowledge;
namespace g = kvp::geometry;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// Payload numbers to 1 urad / 0.1 ms / 1 um: far below what the arm resolves, and the payload
// stays short (no 1e-33 round-off residues).
double rounded(double v, double unit) {
  const double r = std::round(v / unit) * unit;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

}  // namespace

double GeometricOracleStats::ik_time() const { return sum(ik_times); }
double GeometricOracleStats::path_time() const { return sum(path_times); }

std::expected<std::shared_ptr<const GeometricRobot>, std::string> GeometricRobot::load(
    const std::string& urdf_path) {
  auto robot = std::make_shared<GeometricRobot>();
  auto model = g::load_robot_model(urdf_path);
  if (!model) return std::unexpected(model.error().message);
  robot->model = std::make_unique<g::RobotModel>(std::move(*model));
  auto geometry = g::RobotGeometry::create(*robot->model);
  if (!geometry) return std::unexpected(geometry.error().message);
  robot->geometry = std::make_unique<g::RobotGeometry>(std::move(*geometry));
  auto arm = g::KinematicChain::create(*robot->model, "arm");
  if (!arm) return std::unexpected(arm.error().message);
  robot->arm = std::make_unique<g::KinematicChain>(std::move(*arm));
  auto camera = g::KinematicChain::create(*robot->model, "camera");
  if (!camera) return std::unexpected(camera.error().message);
  robot->camera = std::make_unique<g::KinematicChain>(std::move(*camera));
  // The folded arm of deploy/scenarios/mobile_manipulation.yaml (lifts 2.0, -2.0, -1.0).
  // Links that touch a held block: the gripper body and the fingers.
  for (const char* name : {"katana_gripper_link", "katana_r_finger_link", "katana_l_finger_link"}) {
    if (robot->model->find_link(name)) robot->gripper_links.emplace_back(name);
  }
  robot->park = robot->model->home_configuration();
  const std::pair<const char*, double> folded[] = {{"katana_motor2_lift_joint", 2.0},
                                                   {"katana_motor3_lift_joint", -2.0},
                                                   {"katana_motor4_lift_joint", -1.0}};
  for (const auto& [name, value] : folded) {
    if (auto j = robot->model->find_joint(name)) {
      const auto& joint = robot->model->joint(*j);
      robot->park[joint.q_index] = std::clamp(value, joint.limits.lower, joint.limits.upper);
    }
  }
  return std::shared_ptr<const GeometricRobot>(std::move(robot));
}

GeometricOracle::GeometricOracle(std::shared_ptr<const GeometricRobot> robot,
                                 const StackingWorld& world, GeometricOracleOptions options)
    : robot_(std::move(robot)), world_(&world), options_(std::move(options)) {}

std::optional<k::StateFootprint> GeometricOracle::footprint(const k::Task& task,
                                                            k::ExternAtomId e) const {
  const auto& atom = task.extern_atoms()[e];
  const k::ObjectId l = atom.args.back();
  if (!world_->is_location(l)) return std::nullopt;
  const double radius =
      atom.name == "isFreeVolume" ? world_->options().block_size * 1.5 : options_.near_radius;
  k::StateFootprint fp;
  for (k::ObjectId b : world_->blocks_near(l, radius)) {
    if (world_->location_term(b) >= 0) fp.terms.push_back(world_->location_term(b));
    if (world_->in_hand_atom(b) >= 0) fp.atoms.push_back(world_->in_hand_atom(b));
  }
  // Which block the hand holds moves with the arm (carry_held_object).
  if (atom.name == "isReachableLocation" && options_.carry_held_object) {
    for (k::ObjectId b : world_->blocks()) {
      if (world_->in_hand_atom(b) >= 0) fp.atoms.push_back(world_->in_hand_atom(b));
    }
  }
  // The queried object itself (isVisible / isFreeVolume) is excluded or placed by the query,
  // but its inHand and location still decide whether it is in the scene.
  if (atom.args.size() == 2) {
    const k::ObjectId o = atom.args[0];
    if (world_->location_term(o) >= 0) fp.terms.push_back(world_->location_term(o));
    if (world_->in_hand_atom(o) >= 0) fp.atoms.push_back(world_->in_hand_atom(o));
  }
  std::sort(fp.terms.begin(), fp.terms.end());
  fp.terms.erase(std::unique(fp.terms.begin(), fp.terms.end()), fp.terms.end());
  std::sort(fp.atoms.begin(), fp.atoms.end());
  fp.atoms.erase(std::unique(fp.atoms.begin(), fp.atoms.end()), fp.atoms.end());
  return fp;
}

k::ExternResult GeometricOracle::evaluate(const k::Task& task, k::ExternAtomId e,
                                          const k::KnowledgeState& s) {
  const auto t0 = Clock::now();
  ++stats_.evaluations;
  const auto& atom = task.extern_atoms()[e];
  k::ExternResult r;
  const k::ObjectId l = atom.args.back();
  if (world_->is_location(l) && !world_->location(l).on_floor) {
    if (atom.name == "isReachableLocation" && atom.args.size() == 1) {
      r = reachable(l, s);
    } else if (atom.name == "isVisible" && atom.args.size() == 2) {
      r = visible(atom.args[0], l, s);
    } else if (atom.name == "isFreeVolume" && atom.args.size() == 2) {
      r = free_volume(atom.args[0], l, s);
    } else {
      r.payload = "unknown extern " + task.extern_name(e);
    }
  } else if (atom.name == "isReachableLocation" && world_->is_location(l)) {
    // `home` is on the floor, in open space: the base can always go there.
    r.value = true;
    const auto& p = world_->location(l).position;
    MotionPayload motion;
    motion.base_goal = {p.x(), p.y(), 0.0};
    r.payload = encode_motion(motion);
  }
  stats_.total_time += since(t0);
  return r;
}

std::vector<g::Pose> GeometricOracle::base_candidates(k::ObjectId l, double standoff) const {
  const auto& info = world_->location(l);
  std::vector<g::Pose> out;
  for (double offset : options_.base_yaw_offsets) {
    const double yaw = info.approach_yaw + offset;
    g::Se2Pose p{info.position.x() - standoff * std::cos(yaw),
                 info.position.y() - standoff * std::sin(yaw), yaw};
    out.push_back(g::to_pose(p));
  }
  return out;
}

Eigen::VectorXd GeometricOracle::ik_seed(int i) const {
  if (i == 0) return robot_->park;
  // Restart seeds: uniform in the arm's limits, the i-th always the same (equal footprints,
  // equal answers).
  std::mt19937_64 rng(static_cast<std::uint64_t>(i));
  Eigen::VectorXd q = robot_->park;
  const Eigen::VectorXd lo = robot_->arm->lower_limits(), hi = robot_->arm->upper_limits();
  Eigen::VectorXd x(robot_->arm->dof());
  for (int k = 0; k < x.size(); ++k) {
    x[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
  }
  robot_->arm->insert(x, q);
  return q;
}

const std::optional<Eigen::VectorXd>& GeometricOracle::kinematic_solution(
    const IkKey& key, int seed, const g::IkTarget& target) {
  auto& entry = ik_cache_[key];
  if (entry.size() <= static_cast<size_t>(seed)) entry.resize(seed + 1);
  auto& slot = entry[seed];
  if (slot.computed) {
    ++stats_.ik_cache_hits;
    return slot.q;
  }
  slot.computed = true;
  g::IkOptions ik;
  ik.max_seeds = 1;
  const auto t0 = Clock::now();
  auto result = g::solve_ik(*robot_->arm, target, ik_seed(seed), ik, nullptr);
  stats_.ik_times.push_back(since(t0));
  ++stats_.ik_calls;
  if (result && result->status == g::IkStatus::kSolved) slot.q = result->q;
  return slot.q;
}

k::ExternResult GeometricOracle::reachable(k::ObjectId l, const k::KnowledgeState& s) {
  const auto near = world_->blocks_near(l, options_.near_radius);
  g::Scene scene = world_->scene(s, &near);
  g::RobotCollisionChecker checker(*robot_->geometry, &scene);
  bool holding = false;
  if (options_.carry_held_object) {
    for (k::ObjectId b : world_->blocks()) {
      const k::AtomId a = world_->in_hand_atom(b);
      if (a < 0 || s.kf(a) != k::Truth::kTrue || holding) continue;
      holding = true;
      const double h = world_->options().block_size / 2 - 0.001;
      // The block centre at the tool frame (the grasp puts the tool at the block centre).
      (void)checker.attach({world_->name(b), robot_->model->link(robot_->arm->tip_link()).name,
                            g::ConvexSet({*g::make_box(Eigen::Vector3d::Constant(h))}),
                            robot_->gripper_links});
    }
  }
  // The block at l (if any) is the one grasped: the fingers close around it. Holding a block,
  // a block at l is never a motion's goal (putDown needs isFreeVolume there), so excluding it
  // too costs nothing and keeps the search's answers those of the grasp.
  g::Exclusions exclude;
  for (k::ObjectId b : near) {
    if (world_->block_location(s, b) == l) exclude.push_back(world_->name(b));
  }
  checker.set_scene_exclusions(exclude);
  const Eigen::Vector3d location_w = world_->location(l).position;
  k::ExternResult r;
  const auto bases = base_candidates(l, options_.standoff);
  std::string last_failure = "no base pose free of the scene";
  for (size_t bi = 0; bi < bases.size() && !r.value; ++bi) {
    const g::Pose& X_WB = bases[bi];
    checker.set_base_pose(X_WB);
    if (!checker.is_valid(robot_->park)) continue;  // the base (folded arm) collides
    const Eigen::Vector3d toward = X_WB.linear().col(0);
    const g::Pose X_BW = X_WB.inverse();
    for (size_t pi = 0; pi < options_.approach_pitches.size() && !r.value; ++pi) {
      const double pitch = options_.approach_pitches[pi];
      const Eigen::Vector3d approach_w =
          std::cos(pitch) * toward - std::sin(pitch) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d target_w =
          holding ? Eigen::Vector3d(location_w - options_.place_retreat * approach_w +
                                    options_.place_lift * Eigen::Vector3d::UnitZ())
                  : location_w;
      const auto target =
          g::IkTarget::position_approach(X_BW * target_w, X_BW.linear() * approach_w);
      // Collision-free IK: the solutions of the target alone (cached, they do not depend on the
      // state), taken in seed order, the first one free of this state's scene.
      for (int seed = 0; seed < std::max(1, options_.ik_seeds) && !r.value; ++seed) {
        const IkKey key{l, static_cast<int>(bi), static_cast<int>(pi), holding};
        const auto& q = kinematic_solution(key, seed, target);
        // The reason names the reach asked for (target to base origin), for explanations.
        const double reach = (target_w - X_WB.translation()).norm();
        if (!q) {
          last_failure = fmt::format("no IK solution at {:.2f} m", reach);
          continue;
        }
        if (!checker.is_valid(*q)) {
          last_failure = fmt::format("no collision-free IK at {:.2f} m", reach);
          continue;
        }
        MotionPayload motion;
        motion.base_goal = {rounded(X_WB.translation().x(), 1e-6),
                            rounded(X_WB.translation().y(), 1e-6),
                            rounded(std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0)), 1e-6)};
        for (int index : robot_->arm->q_indices()) {
          motion.joint_names.push_back(
              robot_->model->joint(robot_->model->movable_joints()[index]).name);
        }
        if (options_.plan_motions) {
          auto planned = arm_motion(checker, *q);
          if (!planned) {
            last_failure = "no swept-checked arm motion";
            continue;
          }
          motion.arm = std::move(*planned);
        } else {
          motion.arm.push_back({0.0, arm_values(*q)});
        }
        r.value = true;
        r.payload = encode_motion(motion);
      }
    }
  }
  if (!r.value) r.payload = last_failure;
  stats_.collision_checks += static_cast<long>(checker.check_count());
  return r;
}

std::vector<double> GeometricOracle::arm_values(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd x = robot_->arm->extract(q);
  std::vector<double> out;
  for (int i = 0; i < x.size(); ++i) out.push_back(rounded(x[i], 1e-6));
  return out;
}

std::optional<std::vector<TimedPoint>> GeometricOracle::arm_motion(
    const g::RobotCollisionChecker& checker, const Eigen::VectorXd& q_goal) {
  g::ArmMotionOptions mopt;
  mopt.plan.time_limit = options_.path_time_limit;
  mopt.plan.try_direct = true;
  mopt.plan.seed = 1;  // deterministic: the same inputs give the same path
  mopt.max_attempts = 2;
  const auto t0 = Clock::now();
  auto motion = g::plan_arm_motion(*robot_->arm, checker, robot_->park, q_goal, mopt);
  stats_.path_times.push_back(since(t0));
  ++stats_.path_calls;
  if (motion) {
    stats_.collision_checks += static_cast<long>(motion->plan.validity_checks);
    stats_.swept_time += motion->swept_time;
    if (motion->swept_checked) ++stats_.swept_checks;
    if (motion->swept_certified) ++stats_.swept_certified;
  }
  if (!motion || motion->status != g::PlanStatus::kSolved) return std::nullopt;
  std::vector<TimedPoint> points;
  for (const auto& sample : motion->trajectory.sample_at_rate(options_.trajectory_rate_hz)) {
    if (!points.empty() && !(sample.t > points.back().t)) continue;
    points.push_back({rounded(sample.t, 1e-4), arm_values(sample.q)});
  }
  return points;
}

k::ExternResult GeometricOracle::visible(k::ObjectId o, k::ObjectId l, const k::KnowledgeState& s) {
  const auto near = world_->blocks_near(l, options_.near_radius);
  g::Scene scene = world_->scene(s, &near);
  const g::ConvexSet target = world_->block_at(l);
  const g::Pose X_BC = robot_->camera->tip_pose(robot_->park);
  g::VisibilityOptions vopt;
  vopt.min_visible_fraction = options_.min_visible_fraction;
  // The target is o's box at l: o itself (wherever the knowledge puts it) never occludes it.
  vopt.exclude.push_back(world_->name(o));
  k::ExternResult r;
  std::vector<g::Pose> poses;
  for (double d : options_.view_standoffs) {
    for (const g::Pose& X_WB : base_candidates(l, d)) poses.push_back(X_WB);
  }
  for (const g::Pose& X_WB : poses) {
    auto v = g::visibility(scene, target, options_.camera, X_WB * X_BC, vopt);
    ++stats_.visibility_queries;
    if (v && !v->visible) {
      r.payload = fmt::format("not visible: inside cone {}, {} of {} lines of sight free{}{}",
                              v->inside_cone, v->visible_samples, v->samples,
                              v->occluders.empty() ? "" : ", occluded by ",
                              v->occluders.empty() ? "" : v->occluders.front());
    }
    if (v && v->visible) {
      r.value = true;
      r.payload = fmt::format("camera at base {:.3f} {:.3f}, {} of {} lines of sight free",
                              X_WB.translation().x(), X_WB.translation().y(), v->visible_samples,
                              v->samples);
      break;
    }
  }
  return r;
}

k::ExternResult GeometricOracle::free_volume(k::ObjectId o, k::ObjectId l,
                                             const k::KnowledgeState& s) {
  const auto near = world_->blocks_near(l, world_->options().block_size * 1.5);
  g::Scene scene = world_->scene(s, &near);
  // o itself is normally in the hand (the precondition); if the knowledge still places it
  // somewhere, that is where it comes from, not an obstacle.
  const g::Exclusions exclude = {world_->name(o)};
  k::ExternResult r;
  const double shrink = 0.001;
  const g::ConvexSet placed = world_->block_at(l, shrink);
  ++stats_.collision_checks;
  const auto hits = scene.colliding(placed, exclude);
  if (!hits.empty()) {
    r.payload = "occupied by " + hits.front();
    return r;
  }
  // Supported: a slab from 2 mm below the block's bottom face to 0.5 mm below it.
  const double h = world_->options().block_size / 2;
  auto slab_piece = g::make_box(Eigen::Vector3d(h - shrink, h - shrink, 0.00075));
  g::ConvexSet slab({*slab_piece});
  const auto& p = world_->location(l).position;
  (void)slab.set_pose(g::make_translation(p.x(), p.y(), p.z() - h - 0.00125));
  ++stats_.collision_checks;
  const auto support = scene.colliding(slab, exclude);
  if (support.empty()) {
    r.payload = "unsupported";
    return r;
  }
  r.value = true;
  r.payload = "rests on " + support.front();
  return r;
}

namespace {

class OwningStackingOracle : public k::ExternOracle {
 public:
  OwningStackingOracle(std::unique_ptr<StackingWorld> world,
                       std::shared_ptr<const GeometricRobot> robot, GeometricOracleOptions options)
      : world_(std::move(world)), oracle_(std::move(robot), *world_, std::move(options)) {}
  std::optional<k::StateFootprint> footprint(const k::Task& task,
                                             k::ExternAtomId e) const override {
    return oracle_.footprint(task, e);
  }
  k::ExternResult evaluate(const k::Task& task, k::ExternAtomId e,
                           const k::KnowledgeState& s) override {
    return oracle_.evaluate(task, e, s);
  }

 private:
  std::unique_ptr<StackingWorld> world_;  // pinned: the oracle refers to it
  GeometricOracle oracle_;
};

}  // namespace

std::expected<std::unique_ptr<k::ExternOracle>, std::string> make_stacking_oracle(
    std::shared_ptr<const GeometricRobot> robot, const k::Task& task,
    const k::ast::Problem& problem, const WorldLayoutOptions& layout,
    GeometricOracleOptions options) {
  auto world = StackingWorld::create(task, problem, layout);
  if (!world) return std::unexpected(world.error());
  return std::make_unique<OwningStackingOracle>(std::make_unique<StackingWorld>(std::move(*world)),
                                                std::move(robot), std::move(options));
}

}  // namespace kvp::server::core
