// An agent that stalls for longer than its liveliness lease (a robot computer swapping, a
// network partition) is lost to the server during its step, and back a moment later, still
// running that step. The step is asked about when the agent returns, not handed to another
// robot: every request succeeds, no step starts twice and no robot serves two requests at once.
// Before (56949e9) the request was replanned at once onto another robot, which was then sent
// steps for a container in the stalled robot's hand (tests/bench/README.md, fleet, "A stalled
// server": the same with the server stalled instead, which loses its agents only when Cyclone
// expires their leases before it reads their queued heartbeats, a race). DDS domain 214.

#include <gtest/gtest.h>

#include <signal.h>

#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "fleet_run.h"

namespace kvp::test {
namespace {

using namespace std::chrono_literals;

TEST(FleetStall, AnAgentStalledLongerThanItsLeaseIsAskedAboutItsStepNotReplaced) {
  // Slow simulated time (4 s per second) keeps a step running when the stall begins; a wait
  // for lost agents well above the stall, so that the agent's return is what this tests.
  RobotFleet fleet({.domain = 214,
                    .robots = 3,
                    .containers = 6,
                    .speed = 4,
                    .agent_lease = 1,
                    .lost_agent_wait = 15});
  ASSERT_TRUE(fleet.start(60s));
  pid_t agent = 0;
  for (const auto& [label, pid] : fleet.processes()) {
    if (label == "agent r01") agent = pid;
  }
  ASSERT_GT(agent, 0);
  std::vector<msg::PlanRequest> requests;
  for (int i = 1; i <= 6; ++i) requests.push_back(fleet.request(fmt::format("s-{}", i), i));
  bool stalled = false;
  const auto run = run_all(fleet, requests, 240s, [&] {
    // As soon as r01 has started a step: stop its agent process (arm and force) for 3 s, three
    // times its lease and above the server's agent_stale_after (2 s).
    const auto until = std::chrono::steady_clock::now() + 60s;
    auto r01_started = [&] {
      for (const auto& s : fleet.started_steps())
        if (s.robot == "r01") return true;
      return false;
    };
    while (!r01_started() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(10ms);
    }
    stalled = kill(agent, SIGSTOP) == 0;
    std::this_thread::sleep_for(3s);
    kill(agent, SIGCONT);
  });
  ASSERT_TRUE(stalled);
  for (const auto& [id, state] : run.outcome) EXPECT_EQ(state, msg::RequestState::kSucceeded) << id;
  EXPECT_EQ(run.outcome.size(), 6u);
  EXPECT_EQ(fleet.repeated_executions(), std::vector<std::string>{});
  EXPECT_EQ(overlapping_requests(fleet), std::vector<std::string>{});
  const std::string log = fleet.server(0)->output();
  EXPECT_NE(log.find("agent r01/arm lost during step "), std::string::npos)
      << "the stall must have cost r01's arm agent its lease during a step:\n"
      << log;
  EXPECT_NE(log.find("agent r01/arm is back"), std::string::npos) << log;
}

}  // namespace
}  // namespace kvp::test
