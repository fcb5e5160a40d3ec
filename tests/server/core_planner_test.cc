// The core plan -> wire plan conversion of kvp-server: motions from the oracle's payloads.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "server/core/motion_payload.h"
#include "server/shell/core_planner.h"

using namespace kvp;

namespace {

server::core::MotionPayload arm_motion() {
  server::core::MotionPayload m;
  m.base_goal = {0.5, 1.0, 0.25};
  m.joint_names = {"j1", "j2"};
  m.arm = {{0.0, {0.0, 0.1}}, {0.5, {0.2, 0.3}}, {1.25, {0.4, 0.5}}};
  return m;
}

}  // namespace

TEST(CorePlanner, AStepsMotionComesFromItsMotionPayload) {
  // Beside another extern*'s payload, as the planning core gives them.
  auto motion =
      server::motion_from_payloads({"grasp-top", server::core::encode_motion(arm_motion())});
  ASSERT_TRUE(motion) << motion.error();
  EXPECT_EQ(motion->joints.joint_names, (std::vector<std::string>{"j1", "j2"}));
  ASSERT_EQ(motion->joints.points.size(), 3u);
  EXPECT_DOUBLE_EQ(motion->joints.points[2].time_from_start, 1.25);
  EXPECT_DOUBLE_EQ(motion->joints.points[1].positions[1], 0.3);
  // No base path: the goal pose is the one base point, reached when the arm's motion ends.
  ASSERT_EQ(motion->base.size(), 1u);
  EXPECT_DOUBLE_EQ(motion->base[0].time_from_start, 1.25);
  EXPECT_DOUBLE_EQ(motion->base[0].pose.x, 0.5);
  EXPECT_DOUBLE_EQ(motion->base[0].pose.theta, 0.25);

  auto none = server::motion_from_payloads({"grasp-top"});
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->joints.points.empty());
  EXPECT_TRUE(none->base.empty());
}

TEST(CorePlanner, AMotionPayloadThatDoesNotDecodeRefusesThePlan) {
  server::core::Plan plan;
  plan.status = server::core::Status::kSolved;
  server::core::Node step;
  step.kind = server::core::Node::Kind::kAction;
  step.step_id = 1;
  step.action = "moveCloseTo";
  step.payloads = {"motion 1 base 0.5 nan"};
  step.edges = {{{}, 1}};
  server::core::Node goal;
  goal.step_id = 2;
  plan.nodes = {step, goal};
  auto wire = server::to_wire(plan);
  EXPECT_EQ(wire.status, msg::PlanStatus::kInvalid);
  EXPECT_NE(wire.reason.find("step 1 (moveCloseTo)"), std::string::npos) << wire.reason;
  EXPECT_TRUE(wire.nodes.empty());
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// force_sensing with the world's object_at relation, and a world where c2 is on the target.
std::shared_ptr<const server::core::PlanningCore> force_core() {
  using server::core::Role;
  server::core::CoreConfig c;
  c.domains.push_back({"force_sensing",
                       std::string(KVP_DEPLOY_DIR) + "/domains/force_sensing.kvp",
                       {{"grasp", Role::kArm},
                        {"lift", Role::kForceSensor},
                        {"transferFast", Role::kArm},
                        {"transferUpright", Role::kArm},
                        {"putDown", Role::kArm}}});
  c.domains[0].object_at = "on";
  auto made = server::core::PlanningCore::create(c);
  if (!made) throw std::runtime_error(made.error());
  return std::make_shared<const server::core::PlanningCore>(std::move(*made));
}

server::WorldView world_with_c2_on_target() {
  msg::WorldState w;
  w.source_id = "simulator";
  w.locations = {{"source", {{0, 0, 0}, {}}}, {"target", {{1, 0, 0}, {}}}};
  msg::ObjectState c1, c2;
  c1.id = "c1";
  c1.pose.position = {0, 0, 0};
  c2.id = "c2";
  c2.pose.position = {1, 0, 0};
  w.objects = {c1, c2};
  return {{"simulator", w}};
}

bool mentions(const msg::Plan& plan, const std::string& object) {
  for (const auto& n : plan.nodes) {
    for (const auto& a : n.arguments) {
      if (a == object) return true;
    }
  }
  return false;
}

}  // namespace

// Issue 17, item 1: the plan says which facts of the problem the world state replaced, and
// ignore_world (kvp plan --no-world) plans from the problem alone.
TEST(CorePlanner, ThePlanListsTheFactsTheWorldReplacedAndIgnoreWorldPlansWithout) {
  server::CorePlanner planner(force_core());
  server::PlanJob job;
  job.request_id = "w";
  job.client_id = "c";
  job.revision = 1;
  job.request.request_id = "w";
  job.request.domain = "force_sensing";
  job.request.problem = read_text(std::string(KVP_DEPLOY_DIR) + "/domains/problems/force-02.kvp");
  job.cancel = std::make_shared<std::atomic<bool>>(false);
  const auto world = world_with_c2_on_target();

  const auto with_world = planner.plan(job, world).plan;
  ASSERT_EQ(with_world.status, msg::PlanStatus::kSolved) << with_world.reason;
  ASSERT_EQ(with_world.world_overrides.size(), 1u);
  EXPECT_EQ(with_world.world_overrides[0], (msg::WorldOverride{"on(c2, ?)", "source", "target"}));
  EXPECT_FALSE(mentions(with_world, "c2"));  // nothing left to do on c2
  EXPECT_TRUE(planner.world_contradiction(job.request, {}, {}, world));

  job.request.options.ignore_world = true;
  const auto alone = planner.plan(job, world).plan;
  ASSERT_EQ(alone.status, msg::PlanStatus::kSolved) << alone.reason;
  EXPECT_TRUE(alone.world_overrides.empty());
  EXPECT_TRUE(mentions(alone, "c2"));  // the problem says c2 is on the source
  // Nor is a request planned without the world replanned for what the world shows.
  EXPECT_FALSE(planner.world_contradiction(job.request, {}, {}, world));
}
