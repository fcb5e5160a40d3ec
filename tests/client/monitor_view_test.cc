// Unit tests of the monitor's frame: node states, the current step, the branch taken, progress.

#include <gtest/gtest.h>

#include "client/monitor_view.h"
#include "plans.h"

using namespace kvp;
using namespace kvp::client;

namespace {

msg::ExecutionStatus running_status() {
  msg::ExecutionStatus s;
  s.request_id = "r1";
  s.revision = 2;
  s.state = msg::RequestState::kExecuting;
  s.progress = 0.5f;
  // As the server reports it: only the first node of the branch not taken is skipped.
  s.nodes = {{10, msg::NodeState::kDone},    {11, msg::NodeState::kDone},
             {12, msg::NodeState::kDone},    {13, msg::NodeState::kActive},
             {14, msg::NodeState::kPending}, {15, msg::NodeState::kSkipped},
             {16, msg::NodeState::kPending}, {17, msg::NodeState::kPending},
             {18, msg::NodeState::kPending}};
  s.active_steps = {13};
  s.branches = {{12, test::flag(true)}};
  return s;
}

}  // namespace

TEST(MonitorFrame, ShowsStatesCurrentStepAndBranchTaken) {
  const auto plan = test::branching_plan();
  const auto status = running_status();
  const std::string expected =
      "request r1   executing   revision 2   [##########----------]  50%\n"
      "[x] [r2:10] move robot1 hall kitchen  (robot1/base)\n"
      "[x] [r2:11] sense-spillable cup1  (robot1/force_sensor)  senses spillable(cup1)\n"
      "[x] [r2:12] branch on spillable(cup1)\n"
      "      true: (taken)\n"
      "[>]     [r2:13] pick cup1  (robot1/arm)  <== current\n"
      "[ ]     [r2:14] Goal!\n"
      "      false:\n"
      "[-]     [r2:15] sense-color cup1  (robot1/arm)  senses color(cup1)\n"
      "[-]     [r2:16] branch on color(cup1)\n"
      "          red:\n"
      "[-]         [r2:17] Goal!\n"
      "          blue:\n"
      "[-]         [r2:18] Goal!\n";
  EXPECT_EQ(render_monitor_frame("r1", &plan, &status, {}), expected);
}

TEST(MonitorFrame, ColorHighlightsTheCurrentStep) {
  const auto plan = test::branching_plan();
  const auto status = running_status();
  MonitorStyle style;
  style.color = true;
  const auto frame = render_monitor_frame("r1", &plan, &status, style);
  EXPECT_NE(frame.find("\x1b[7m[>]     [r2:13] pick cup1"), std::string::npos) << frame;
}

TEST(MonitorFrame, StatusOfAnotherRevisionDoesNotColourTheTree) {
  const auto plan = test::branching_plan();
  auto status = running_status();
  status.revision = 1;  // still about the old plan
  const auto frame = render_monitor_frame("r1", &plan, &status, {});
  EXPECT_EQ(frame.find("[x]"), std::string::npos) << frame;
  EXPECT_EQ(frame.find("current"), std::string::npos) << frame;
  EXPECT_NE(frame.find("revision 1"), std::string::npos);
}

TEST(MonitorFrame, BeforeAnythingArrived) {
  const auto frame = render_monitor_frame("r9", nullptr, nullptr, {});
  EXPECT_NE(frame.find("r9"), std::string::npos);
  EXPECT_NE(frame.find("no status yet"), std::string::npos);
  EXPECT_NE(frame.find("no plan yet"), std::string::npos);
}

TEST(MonitorFrame, TerminalStatusShowsReason) {
  const auto plan = test::branching_plan();
  auto status = running_status();
  status.state = msg::RequestState::kFailed;
  status.reason = "step [13] failed";
  status.active_steps.clear();
  status.nodes[3].state = msg::NodeState::kFailed;
  const auto frame = render_monitor_frame("r1", &plan, &status, {});
  EXPECT_NE(frame.find("failed"), std::string::npos);
  EXPECT_NE(frame.find("reason: step [13] failed"), std::string::npos);
  EXPECT_NE(frame.find("[!]     [r2:13] pick cup1"), std::string::npos) << frame;
}

// After a replanning the status still lists the branches earlier revisions took; a step id of
// revision 1 is another step than the same id of revision 2, so only this revision's branches
// mark an outcome as taken (issue 17: "[3] grasp c2 -> true" put revision 1's branch on
// revision 2's node 3).
TEST(MonitorFrame, BranchesOfAnEarlierRevisionAreNotShownOnThisOne) {
  const auto plan = test::branching_plan();  // revision 2
  auto status = running_status();
  status.branches = {{12, test::flag(false), 1}};  // taken on revision 1's node 12
  auto frame = render_monitor_frame("r1", &plan, &status, {});
  EXPECT_EQ(frame.find("(taken)"), std::string::npos) << frame;
  status.branches.push_back({12, test::flag(true), 2});
  frame = render_monitor_frame("r1", &plan, &status, {});
  EXPECT_NE(frame.find("true: (taken)"), std::string::npos) << frame;
  EXPECT_EQ(frame.find("false: (taken)"), std::string::npos) << frame;
}
