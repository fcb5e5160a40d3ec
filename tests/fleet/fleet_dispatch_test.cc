// Fleet dispatch in real processes: requests outnumbering the robots queue (their status and
// `kvp status` show the robot and the place in its queue), every robot serves, and two requests
// never hold one robot at once (the agents' execution logs); the nearest idle robot is chosen.
// DDS domains 211 and 213.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "command.h"
#include "fleet_run.h"

namespace kvp::test {
namespace {

using namespace std::chrono_literals;

TEST(FleetDispatch, RequestsOutnumberingRobotsQueueAndNeverShareARobot) {
  // Slow simulated time (4 s per second, not 200) keeps the queue standing for about 7 s: each
  // `kvp status` run needs its own discovery, which under a loaded CI box takes long enough to
  // miss a queue that lasts a fraction of a second.
  RobotFleet fleet({.domain = 211, .robots = 3, .containers = 12, .speed = 4});
  ASSERT_TRUE(fleet.start(60s));
  std::vector<msg::PlanRequest> requests;
  for (int i = 1; i <= 12; ++i) requests.push_back(fleet.request(fmt::format("q-{}", i), i));
  std::string table;
  const auto run = run_all(fleet, requests, 240s, [&] {
    // `kvp status` lists each request's robot and queue place while they run.
    const auto until = std::chrono::steady_clock::now() + 90s;
    while (table.find("(#") == std::string::npos && std::chrono::steady_clock::now() < until) {
      table = run_command(fmt::format("{} --domain-id 211 --timeout 10 status", KVP_CLI_BIN)).out;
      std::this_thread::sleep_for(50ms);
    }
  });
  for (const auto& [id, state] : run.outcome) EXPECT_EQ(state, msg::RequestState::kSucceeded) << id;
  EXPECT_EQ(run.outcome.size(), 12u);
  EXPECT_GT(run.queued_statuses, 0) << "12 requests over 3 robots: some must have queued";
  EXPECT_NE(table.find("ROBOT (QUEUE)"), std::string::npos) << table;
  EXPECT_NE(table.find("(#"), std::string::npos) << "kvp status never showed a queue:\n" << table;
  std::set<std::string> robots;
  for (const auto& [id, robot] : run.robot) robots.insert(robot);
  EXPECT_EQ(robots.size(), 3u) << "every robot must serve";
  // grasp, lift, transfer, putDown per container.
  EXPECT_GE(fleet.started_steps().size(), 4u * 12);
  EXPECT_EQ(fleet.repeated_executions(), std::vector<std::string>{});
  EXPECT_EQ(overlapping_requests(fleet), std::vector<std::string>{});
}

// The world state places the robots (r03 nearest the tables, r01 farthest): one request at a
// time goes to the nearest idle robot every time; two at once to the two nearest, since an idle
// robot comes before a queue however far it is. DDS domain 213.
TEST(FleetDispatch, TheNearestIdleRobotTakesTheRequest) {
  RobotFleet fleet({.domain = 213, .robots = 3, .containers = 4, .nearest_last = true});
  ASSERT_TRUE(fleet.start(60s));
  for (int i = 1; i <= 2; ++i) {
    const auto run = run_all(fleet, {fleet.request(fmt::format("n-{}", i), i)}, 120s);
    ASSERT_EQ(run.outcome.size(), 1u);
    EXPECT_EQ(run.outcome.begin()->second, msg::RequestState::kSucceeded);
    EXPECT_EQ(run.robot.at(fmt::format("n-{}", i)), "r03") << "the nearest robot is idle";
  }
  const auto run = run_all(fleet, {fleet.request("n-3", 3), fleet.request("n-4", 4)}, 120s);
  std::set<std::string> robots;
  for (const auto& [id, robot] : run.robot) robots.insert(robot);
  EXPECT_EQ(robots, (std::set<std::string>{"r02", "r03"}));
  for (const auto& [id, state] : run.outcome) EXPECT_EQ(state, msg::RequestState::kSucceeded) << id;
  EXPECT_EQ(fleet.repeated_executions(), std::vector<std::string>{});
}

}  // namespace
}  // namespace kvp::test
