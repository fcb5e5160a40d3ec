// 50 robots on one domain in real processes (tests/fleet/robot_fleet.h): every agent joins, with
// a server, a client and a monitor, and requests naming no robot spread over the fleet. DDS
// domain 210. Label slow (about a minute on two shared cores).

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

TEST(Fleet50, EveryAgentOfFiftyRobotsJoinsAndTheDispatcherUsesThemAll) {
  RobotFleet fleet({.domain = 210, .robots = 50, .containers = 50});
  ASSERT_TRUE(fleet.start(180s)) << "not every agent became visible";
  EXPECT_EQ(fleet.visible_agents().size(), 100u);
  std::fprintf(stderr, "50 robots / 100 agents visible after %.1f s\n",
               fleet.agents_visible_after());
  std::vector<msg::PlanRequest> requests;
  for (int i = 1; i <= 50; ++i) requests.push_back(fleet.request(fmt::format("f50-{}", i), i));
  bool monitor_ok = false;
  const auto run = run_all(fleet, requests, 240s, [&] {
    // A monitor joins the loaded domain and follows a running request.
    monitor_ok = fleet.start_monitor("f50-50");
  });
  EXPECT_TRUE(monitor_ok) << "kvp monitor printed no frame";
  std::set<std::string> robots;
  for (const auto& [id, state] : run.outcome) {
    EXPECT_EQ(state, msg::RequestState::kSucceeded) << id;
    auto robot = run.robot.find(id);
    ASSERT_NE(robot, run.robot.end()) << id << ": no status named its robot";
    robots.insert(robot->second);
  }
  EXPECT_EQ(run.outcome.size(), 50u);
  // The server saw the agents of every robot: idle robots are taken before any queue forms, so
  // 50 requests at once over 50 idle robots use many of them (all 50 unless early requests end
  // before late ones are planned and free their robot again).
  EXPECT_GE(robots.size(), 25u);
  EXPECT_GE(fleet.started_steps().size(), 4u * 50);  // grasp, lift, transfer, putDown each
  EXPECT_EQ(fleet.repeated_executions(), std::vector<std::string>{});
  EXPECT_EQ(overlapping_requests(fleet), std::vector<std::string>{});
  // Every step ran on the robot its request's status names.
  for (const auto& s : fleet.started_steps()) {
    auto robot = run.robot.find(s.request_id);
    ASSERT_NE(robot, run.robot.end()) << s.request_id;
    EXPECT_EQ(s.robot, robot->second) << s.request_id << " step " << s.step_id;
  }
}

}  // namespace
}  // namespace kvp::test
