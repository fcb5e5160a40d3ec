// The core plan -> wire plan conversion of kvp-server: motions from the oracle's payloads.
#include <gtest/gtest.h>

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
