// A server that stalls for longer than the agents' liveliness lease (swapping, a debugger, a CPU
// hog) sees every agent's lease expire at once when it resumes, and the agents back a moment
// later, still running their steps. Those steps are asked about, not handed to another robot:
// every request succeeds, no step starts twice and no robot serves two requests at once.
// Before (56949e9), one 6 s stall of the fleet benchmark's server failed 7 of 20 requests, robots
// sent to lift containers held by others (tests/bench/README.md, fleet). DDS domain 214.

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

TEST(FleetStall, AServerStalledLongerThanTheAgentsLeaseLosesNoRequest) {
  // Slow simulated time (4 s per second) keeps every robot inside a step during the stall.
  RobotFleet fleet({.domain = 214, .robots = 3, .containers = 6, .speed = 4, .agent_lease = 1});
  ASSERT_TRUE(fleet.start(60s));
  pid_t server = 0;
  for (const auto& [label, pid] : fleet.processes()) {
    if (label == "server1") server = pid;
  }
  ASSERT_GT(server, 0);
  std::vector<msg::PlanRequest> requests;
  for (int i = 1; i <= 6; ++i) requests.push_back(fleet.request(fmt::format("s-{}", i), i));
  bool stalled = false;
  const auto run = run_all(fleet, requests, 240s, [&] {
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (fleet.started_steps().size() < 3 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(20ms);
    }
    // Three times the lease (1 s) and the server's agent_stale_after (2 s) together.
    stalled = kill(server, SIGSTOP) == 0;
    std::this_thread::sleep_for(3s);
    kill(server, SIGCONT);
  });
  ASSERT_TRUE(stalled);
  for (const auto& [id, state] : run.outcome) EXPECT_EQ(state, msg::RequestState::kSucceeded) << id;
  EXPECT_EQ(run.outcome.size(), 6u);
  EXPECT_EQ(fleet.repeated_executions(), std::vector<std::string>{});
  EXPECT_EQ(overlapping_requests(fleet), std::vector<std::string>{});
  const std::string log = fleet.server(0)->output();
  EXPECT_NE(log.find(" lost during step "), std::string::npos)
      << "the stall must have cost agents their lease:\n"
      << log;
  EXPECT_NE(log.find(" is back"), std::string::npos) << log;
}

}  // namespace
}  // namespace kvp::test
