// GeometricOracle on the stacking task: constructed states with known answers, and a stacking
// problem planned and validated with geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "geometry/motion/base_planner.h"
#include "knowledge/compile.h"
#include "knowledge/parser.h"
#include "knowledge/planner.h"
#include "knowledge/validator.h"
#include "server/core/geometric_oracle.h"
#include "server/core/geometric_world.h"
#include "server/core/motion_payload.h"

namespace kvp::server::core {
namespace {

namespace k = kvp::knowledge;

const std::string kDeploy = KVP_DEPLOY_DIR;

struct Loaded {
  k::ast::Problem problem;
  k::CompiledProblem compiled;
};

Loaded load_problem(const std::string& file) {
  auto dtext = k::read_text_file(kDeploy + "/domains/mobile_manipulation.kvp");
  auto ptext = k::read_text_file(kDeploy + "/domains/problems/" + file);
  if (!dtext || !ptext) throw std::runtime_error("cannot read the deploy domain or problem");
  auto domain = k::parse_domain(*dtext, "domain");
  auto problem = k::parse_problem(*ptext, file);
  if (!domain || !problem) throw std::runtime_error("cannot parse the deploy domain or problem");
  auto compiled = k::compile(*domain, *problem);
  if (!compiled) throw std::runtime_error(compiled.error().to_string());
  return {std::move(*problem), std::move(*compiled)};
}

std::shared_ptr<const GeometricRobot> robot() {
  static auto r = GeometricRobot::load(kDeploy + "/models/katana_robotino.urdf");
  if (!r) throw std::runtime_error(r.error());
  return *r;
}

k::ObjectId object(const k::Task& task, const std::string& name) {
  for (k::ObjectId o = 0; o < static_cast<k::ObjectId>(task.objects().size()); ++o) {
    if (task.objects()[o].name == name) return o;
  }
  throw std::runtime_error("no object " + name);
}

k::ExternAtomId ext(const k::Task& task, const std::string& name,
                    const std::vector<std::string>& args) {
  for (k::ExternAtomId e = 0; e < static_cast<k::ExternAtomId>(task.extern_atoms().size()); ++e) {
    const auto& a = task.extern_atoms()[e];
    if (a.name != name || a.args.size() != args.size()) continue;
    bool match = true;
    for (size_t i = 0; i < args.size(); ++i) match &= task.objects()[a.args[i]].name == args[i];
    if (match) return e;
  }
  throw std::runtime_error("no extern " + name);
}

// Moves block b to location l in the knowledge (and out of the hand).
void put(const k::Task& task, const StackingWorld& world, k::KnowledgeState& s,
         const std::string& b, const std::string& l) {
  const k::ObjectId o = object(task, b);
  s.set_value(world.location_term(o), object(task, l));
  if (world.in_hand_atom(o) >= 0) s.set_kf(world.in_hand_atom(o), k::Truth::kFalse);
}

void hold(const StackingWorld& world, k::KnowledgeState& s, k::ObjectId o) {
  s.set_kf(world.in_hand_atom(o), k::Truth::kTrue);
}

class GeometricOracleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    loaded_ = std::make_unique<Loaded>(load_problem("stacking-03.kvp"));
    auto w = StackingWorld::create(task(), loaded_->problem);
    ASSERT_TRUE(w.has_value()) << w.error();
    world_ = std::make_unique<StackingWorld>(std::move(*w));
  }
  const k::Task& task() const { return loaded_->compiled.task; }
  std::unique_ptr<Loaded> loaded_;
  std::unique_ptr<StackingWorld> world_;
};

TEST_F(GeometricOracleTest, DefaultLayoutForThreeBlocks) {
  // The default world (geometric_world.h): platforms with the top at 0.10 m, 0.05 m blocks;
  // s_b1 on T1, the P0 stack, parking places.
  auto at = [&](const std::string& l) { return world_->location(object(task(), l)).position; };
  EXPECT_TRUE(at("s_b1").isApprox(Eigen::Vector3d(1.0, 1.0, 0.125)));
  EXPECT_TRUE(at("s_b2").isApprox(Eigen::Vector3d(1.0, 0.0, 0.125)));
  EXPECT_TRUE(at("s_b3").isApprox(Eigen::Vector3d(1.0, 0.0, 0.175)));
  EXPECT_TRUE(at("g_b1").isApprox(Eigen::Vector3d(1.0, 0.0, 0.125)));
  EXPECT_TRUE(at("g_b3").isApprox(Eigen::Vector3d(1.0, 0.0, 0.225)));
  EXPECT_TRUE(at("p_b1").isApprox(Eigen::Vector3d(1.0, -0.30, 0.125)));
  EXPECT_TRUE(at("p_b3").isApprox(Eigen::Vector3d(1.0, -0.60, 0.125)));
  EXPECT_TRUE(world_->location(object(task(), "home")).on_floor);
  // Initially every block is on its start location: 3 blocks + 2 tables.
  EXPECT_EQ(world_->scene(task().initial_state()).size(), 5u);
}

// The decoded motion of a true isReachableLocation payload: starts folded, ends with the tool at
// the location, respects the velocity limits between samples.
// Returns the tool's final position (world frame).
Eigen::Vector3d final_tool(const GeometricRobot& robot, const MotionPayload& m) {
  Eigen::VectorXd q = robot.park;
  robot.arm->insert(Eigen::Map<const Eigen::VectorXd>(m.arm.back().q.data(), 5), q);
  const geometry::Pose X_WB =
      geometry::to_pose(geometry::Se2Pose{m.base_goal.x, m.base_goal.y, m.base_goal.yaw});
  return X_WB * robot.arm->tip_pose(q).translation();
}

void expect_motion_to(const GeometricRobot& robot, const StackingWorld& world, k::ObjectId l,
                      const std::string& payload) {
  auto m = decode_motion(payload);
  ASSERT_TRUE(m.has_value()) << m.error() << ": " << payload;
  ASSERT_EQ(m->joint_names.size(), 5u);
  ASSERT_GE(m->arm.size(), 2u);
  const auto& chain = *robot.arm;
  Eigen::VectorXd q = robot.park;
  for (size_t k = 0; k < 5; ++k) EXPECT_NEAR(m->arm.front().q[k], chain.extract(q)[k], 1e-6);
  for (size_t p = 1; p < m->arm.size(); ++p) {
    const double dt = m->arm[p].t - m->arm[p - 1].t;
    for (size_t k = 0; k < 5; ++k) {
      const auto& joint = robot.model->joint(robot.model->movable_joints()[chain.q_indices()[k]]);
      EXPECT_LE(std::abs(m->arm[p].q[k] - m->arm[p - 1].q[k]),
                joint.limits.max_velocity * dt * 1.001 + 2e-6)
          << joint.name << " point " << p;
    }
  }
  const Eigen::Vector3d tool = final_tool(robot, *m);
  EXPECT_LT((tool - world.location(l).position).norm(), 1e-3) << payload;
}

TEST_F(GeometricOracleTest, ReachableFromTheStandoffWithASweptCheckedMotion) {
  GeometricOracle oracle(robot(), *world_);
  const auto s = task().initial_state();
  for (const char* l : {"s_b1", "s_b3", "g_b3", "p_b3"}) {
    auto r = oracle.evaluate(task(), ext(task(), "isReachableLocation", {l}), s);
    EXPECT_TRUE(r.value) << l << ": " << r.payload;
    EXPECT_EQ(r.payload.find(';'), std::string::npos);
    expect_motion_to(*robot(), *world_, object(task(), l), r.payload);
    auto m = decode_motion(r.payload);
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(std::hypot(m->base_goal.x - world_->location(object(task(), l)).position.x(),
                           m->base_goal.y - world_->location(object(task(), l)).position.y()),
                GeometricOracleOptions{}.standoff, 1e-6);
  }
  EXPECT_GT(oracle.stats().ik_calls, 0);
  EXPECT_GT(oracle.stats().collision_checks, 0);
  EXPECT_EQ(oracle.stats().path_calls, 4);
  EXPECT_EQ(oracle.stats().swept_checks, 4);
  EXPECT_EQ(oracle.stats().path_times.size(), 4u);

  GeometricOracleOptions far;
  far.standoff = 1.2;  // the arm (reach about 0.66 m) cannot span this
  GeometricOracle far_oracle(robot(), *world_, far);
  auto r = far_oracle.evaluate(task(), ext(task(), "isReachableLocation", {"s_b1"}), s);
  EXPECT_FALSE(r.value) << r.payload;
  EXPECT_EQ(r.payload.rfind("no IK solution at ", 0), 0u) << r.payload;
  EXPECT_EQ(r.payload.substr(r.payload.size() - 2), " m") << r.payload;
}

TEST_F(GeometricOracleTest, AnswersDependOnTheFootprintOnlyNotOnHistory) {
  // The IK cache and the per-call planner seed: an oracle that has answered other states first
  // gives the same payload as a fresh one.
  const auto e = ext(task(), "isReachableLocation", {"s_b3"});
  const auto s = task().initial_state();
  GeometricOracle fresh(robot(), *world_);
  const auto first = fresh.evaluate(task(), e, s);
  GeometricOracle used(robot(), *world_);
  auto other = s;
  put(task(), *world_, other, "b2", "p_b2");
  put(task(), *world_, other, "b1", "g_b1");
  (void)used.evaluate(task(), e, other);
  (void)used.evaluate(task(), ext(task(), "isReachableLocation", {"g_b2"}), other);
  const auto again = used.evaluate(task(), e, s);
  EXPECT_EQ(again.value, first.value);
  EXPECT_EQ(again.payload, first.payload);
  EXPECT_GT(used.stats().ik_cache_hits, 0);
}

TEST_F(GeometricOracleTest, AHeldBlockMovesWithTheArmToThePrePlacePose) {
  auto s = task().initial_state();
  put(task(), *world_, s, "b1", "p_b1");
  hold(*world_, s, object(task(), "b1"));
  const auto e = ext(task(), "isReachableLocation", {"p_b2"});
  GeometricOracle oracle(robot(), *world_);
  // Every block's inHand decides what the arm carries.
  const auto fp = oracle.footprint(task(), e);
  ASSERT_TRUE(fp.has_value());
  for (const char* b : {"b1", "b2", "b3"}) {
    const auto a = world_->in_hand_atom(object(task(), b));
    EXPECT_TRUE(std::find(fp->atoms.begin(), fp->atoms.end(), a) != fp->atoms.end()) << b;
  }
  auto r = oracle.evaluate(task(), e, s);
  ASSERT_TRUE(r.value) << r.payload;
  auto m = decode_motion(r.payload);
  ASSERT_TRUE(m.has_value()) << m.error();
  // The motion ends 3 cm back along the approach and 1 cm up from the place pose.
  const GeometricOracleOptions defaults;
  const Eigen::Vector3d place = world_->location(object(task(), "p_b2")).position;
  const Eigen::Vector3d tool = final_tool(*robot(), *m);
  EXPECT_GE(tool.z(), place.z() + defaults.place_lift - 1e-3);
  const Eigen::Vector3d lifted = place + defaults.place_lift * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((tool - lifted).norm(), defaults.place_retreat, 1e-3);
  // Not carrying: the same state's motion ends at the place pose itself.
  GeometricOracleOptions empty_hand;
  empty_hand.carry_held_object = false;
  GeometricOracle plain(robot(), *world_, empty_hand);
  auto p = plain.evaluate(task(), e, s);
  ASSERT_TRUE(p.value) << p.payload;
  expect_motion_to(*robot(), *world_, object(task(), "p_b2"), p.payload);
}

TEST_F(GeometricOracleTest, WithoutMotionPlanningThePayloadIsTheGraspConfiguration) {
  GeometricOracleOptions options;
  options.plan_motions = false;
  GeometricOracle oracle(robot(), *world_, options);
  auto r =
      oracle.evaluate(task(), ext(task(), "isReachableLocation", {"s_b3"}), task().initial_state());
  ASSERT_TRUE(r.value) << r.payload;
  auto m = decode_motion(r.payload);
  ASSERT_TRUE(m.has_value()) << m.error();
  ASSERT_EQ(m->arm.size(), 1u);
  EXPECT_EQ(oracle.stats().path_calls, 0);
}

TEST_F(GeometricOracleTest, AnOccupiedOrUnsupportedVolumeIsNotFree) {
  GeometricOracle oracle(robot(), *world_);
  auto s = task().initial_state();
  const auto b1 = object(task(), "b1");
  hold(*world_, s, b1);
  // g_b1 is where b2 stands.
  EXPECT_FALSE(oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b1", "g_b1"}), s).value);
  // A parking place is free and on the table.
  EXPECT_TRUE(oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b1", "p_b1"}), s).value);
  // b2 and b3 parked: g_b1 is free; g_b2 (one level up) has nothing under it.
  put(task(), *world_, s, "b2", "p_b2");
  put(task(), *world_, s, "b3", "p_b3");
  EXPECT_TRUE(oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b1", "g_b1"}), s).value);
  auto unsupported = oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b2", "g_b2"}), s);
  EXPECT_FALSE(unsupported.value);
  EXPECT_EQ(unsupported.payload, "unsupported");
  // With b1 at g_b1, g_b2 rests on it.
  put(task(), *world_, s, "b1", "g_b1");
  hold(*world_, s, object(task(), "b2"));
  EXPECT_TRUE(oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b2", "g_b2"}), s).value);
}

TEST_F(GeometricOracleTest, VisibleOnTopAndOccludedUnderAnotherBlock) {
  GeometricOracleOptions strict;
  strict.min_visible_fraction = 0.9;
  GeometricOracle oracle(robot(), *world_, strict);
  const auto s = task().initial_state();
  EXPECT_TRUE(oracle.evaluate(task(), ext(task(), "isVisible", {"b1", "s_b1"}), s).value);
  EXPECT_TRUE(oracle.evaluate(task(), ext(task(), "isVisible", {"b3", "s_b3"}), s).value);
  // b2 is under b3: b3 hides its top face.
  EXPECT_FALSE(oracle.evaluate(task(), ext(task(), "isVisible", {"b2", "s_b2"}), s).value);
  EXPECT_GT(oracle.stats().visibility_queries, 0);
}

TEST_F(GeometricOracleTest, FootprintIsTheNearbyBlocksOnly) {
  GeometricOracle oracle(robot(), *world_);
  auto fp = oracle.footprint(task(), ext(task(), "isFreeVolume", {"b1", "p_b1"}));
  ASSERT_TRUE(fp.has_value());
  // p_b1 is b1's own parking place: only b1 can ever be near it.
  ASSERT_EQ(fp->terms.size(), 1u);
  EXPECT_EQ(fp->terms[0], world_->location_term(object(task(), "b1")));
  auto reach = oracle.footprint(task(), ext(task(), "isReachableLocation", {"s_b2"}));
  ASSERT_TRUE(reach.has_value());
  EXPECT_FALSE(reach->terms.empty());
}

TEST_F(GeometricOracleTest, StackingThreePlansAndValidatesWithGeometry) {
  GeometricOracle oracle(robot(), *world_);
  k::PlannerOptions options;
  options.time_limit_s = 60;
  auto result = k::plan(task(), oracle, options);
  ASSERT_EQ(result.status, k::PlanStatus::kSolved) << result.reason;
  EXPECT_GT(oracle.stats().ik_calls, 0);
  GeometricOracle check(robot(), *world_);
  auto v = k::validate(task(), result.plan, check);
  EXPECT_TRUE(v.ok) << v.message;
  // Every moveCloseTo step carries a swept-checked motion (or, to `home`, a base pose).
  int motions = 0;
  for (const auto& node : result.plan.nodes()) {
    for (const auto& payload : node.payloads) {
      auto m = decode_motion(payload);
      ASSERT_TRUE(m.has_value()) << m.error();
      if (!m->arm.empty()) ++motions;
    }
  }
  EXPECT_GT(motions, 0);
  EXPECT_EQ(oracle.stats().swept_checks, oracle.stats().path_calls);
}

// The scenario file's locations (deploy/scenarios/mobile_manipulation.yaml form) for the
// default layout of three blocks.
std::map<std::string, LocationInfo> scenario_locations() {
  std::map<std::string, LocationInfo> m;
  auto at = [&](const char* name, double x, double y, double z) {
    m[name].position = Eigen::Vector3d(x, y, z);
  };
  at("home", 0.0, -1.0, 0.0);
  at("s_b1", 1.0, 1.0, 0.125);
  at("s_b2", 1.0, 0.0, 0.125);
  at("s_b3", 1.0, 0.0, 0.175);
  at("g_b1", 1.0, 0.0, 0.125);
  at("g_b2", 1.0, 0.0, 0.175);
  at("g_b3", 1.0, 0.0, 0.225);
  at("p_b1", 1.0, -0.30, 0.125);
  at("p_b2", 1.0, -0.45, 0.125);
  at("p_b3", 1.0, -0.60, 0.125);
  return m;
}

TEST_F(GeometricOracleTest, WorldFromExplicitLocationsDerivesTablesAndAnswers) {
  auto w = StackingWorld::create(task(), loaded_->problem, {}, scenario_locations());
  ASSERT_TRUE(w.has_value()) << w.error();
  EXPECT_TRUE(w->location(object(task(), "g_b3")).position.isApprox(Eigen::Vector3d(1, 0, 0.225)));
  EXPECT_TRUE(w->location(object(task(), "home")).on_floor);
  // Pads under s_b1, s_b2 (= g_b1) and the three parking places.
  EXPECT_EQ(w->tables().size(), 5u);
  for (const auto& t : w->tables()) {
    EXPECT_NEAR(t.center.z() + t.half_extents.z(), 0.10, 1e-9) << t.name;
  }
  GeometricOracle oracle(robot(), *w);
  auto s = task().initial_state();
  auto r = oracle.evaluate(task(), ext(task(), "isReachableLocation", {"s_b3"}), s);
  EXPECT_TRUE(r.value) << r.payload;
  expect_motion_to(*robot(), *w, object(task(), "s_b3"), r.payload);
  hold(*w, s, object(task(), "b1"));
  EXPECT_TRUE(oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b1", "p_b1"}), s).value);
  EXPECT_FALSE(oracle.evaluate(task(), ext(task(), "isFreeVolume", {"b1", "g_b1"}), s).value);
}

TEST_F(GeometricOracleTest, ObjectsPlacedInCollisionAreErrorsNamingThem) {
  auto expect_error = [&](const std::map<std::string, LocationInfo>& locations,
                          std::vector<TableBox> tables, const std::string& says) {
    auto w = StackingWorld::create(task(), loaded_->problem, {}, locations, std::move(tables));
    ASSERT_FALSE(w.has_value()) << says;
    EXPECT_NE(w.error().find(says), std::string::npos) << w.error();
  };
  auto overlapping = scenario_locations();
  overlapping["s_b1"].position = Eigen::Vector3d(1.0, 0.02, 0.125);  // into b2 at s_b2
  expect_error(overlapping, {}, "blocks b1 (at s_b1) and b2 (at s_b2) overlap");
  // A given table whose top is above s_b1's block centre.
  std::vector<TableBox> tables = {
      {"table_T1", Eigen::Vector3d(1.0, 1.0, 0.075), Eigen::Vector3d(0.2, 0.15, 0.075)},
      {"table_P0", Eigen::Vector3d(1.0, -0.3, 0.05), Eigen::Vector3d(0.2, 0.45, 0.05)}};
  expect_error(scenario_locations(), tables, "block b1 at s_b1 is inside table_T1");
  auto unknown = scenario_locations();
  unknown["kitchen"].position = Eigen::Vector3d(3, 3, 0.5);
  expect_error(unknown, {}, "location kitchen: not a location of the problem");
  auto missing = scenario_locations();
  missing.erase("g_b2");
  expect_error(missing, {}, "location g_b2 has no pose");
  auto sunk = scenario_locations();
  sunk["p_b3"].position.z() = 0.01;
  expect_error(sunk, {}, "location p_b3: on a table but z = 0.01");
}

TEST_F(GeometricOracleTest, OwningFactoryAnswersLikeTheOracle) {
  auto owned = make_stacking_oracle(robot(), task(), loaded_->problem);
  ASSERT_TRUE(owned.has_value()) << owned.error();
  GeometricOracle direct(robot(), *world_);
  auto s = task().initial_state();
  hold(*world_, s, object(task(), "b1"));
  for (const auto& [name, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"isFreeVolume", {"b1", "g_b1"}},
           {"isFreeVolume", {"b1", "p_b1"}},
           {"isReachableLocation", {"s_b3"}}}) {
    const auto e = ext(task(), name, args);
    EXPECT_EQ((*owned)->evaluate(task(), e, s).value, direct.evaluate(task(), e, s).value) << name;
  }
}

}  // namespace
}  // namespace kvp::server::core
