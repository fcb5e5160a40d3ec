// The agent runtime in this process over DDS, with a scripted backend: what a backend can do
// wrong (throw) and protocol corners that need no simulator.

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "drivers/agent.h"
#include "harness.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

enum Domain : uint32_t { kThrows = 50, kStopUnknown = 51 };

class ScriptedBackend : public drivers::Backend {
 public:
  std::vector<std::string> actions() const override { return {"work", "explode"}; }
  drivers::StepOutcome execute(const drivers::StepRequest& step,
                               const drivers::ProgressFn& progress, std::stop_token stop) override {
    ++executions;
    if (step.action == "explode") throw std::runtime_error("boom");
    for (int i = 0; i < 100 && !stop.stop_requested(); ++i) {
      progress(i / 100.0f);
      std::this_thread::sleep_for(2ms);
    }
    if (stop.stop_requested()) return drivers::StepOutcome::canceled("stopped");
    return drivers::StepOutcome::succeeded({msg::OutcomeKind::kValue, false, "done"});
  }
  std::atomic<int> executions{0};
};

// Runs an agent (robot "ip", role arm) on `domain` until destroyed.
struct RunningAgent {
  explicit RunningAgent(uint32_t domain)
      : participant(dds::Participant::create({.domain_id = domain}).value()),
        agent(drivers::Agent::create({.robot_id = "ip", .role = msg::Role::kArm}, participant,
                                     backend)
                  .value()),
        thread([this] { ran = agent->run().has_value(); }) {}
  ~RunningAgent() {
    agent->request_shutdown();
    thread.join();
  }
  ScriptedBackend backend;
  dds::Participant participant;
  std::unique_ptr<drivers::Agent> agent;
  bool ran = false;
  std::thread thread;
};

}  // namespace

TEST(AgentInProcess, ABackendThatThrowsFailsTheStepAndTheAgentGoesOn) {
  test::StepBench bench(kThrows);
  RunningAgent a(kThrows);
  ASSERT_TRUE(bench.wait_for_agent("ip", msg::Role::kArm, 20s));
  ASSERT_TRUE(bench.send(bench.command("ip", msg::Role::kArm, 1, "explode")));
  auto rs = bench.results_until_final(1, 10s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kFailed);
  EXPECT_EQ(rs.back().reason, "backend error: boom");
  ASSERT_TRUE(bench.send(bench.command("ip", msg::Role::kArm, 2, "work")));
  rs = bench.results_until_final(2, 10s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kSucceeded);
  EXPECT_EQ(rs.back().outcome, (msg::Outcome{msg::OutcomeKind::kValue, false, "done"}));
  // Commands for another robot or role are not this agent's.
  ASSERT_TRUE(bench.send(bench.command("other", msg::Role::kArm, 3, "work")));
  ASSERT_TRUE(bench.send(bench.command("ip", msg::Role::kBase, 4, "work")));
  EXPECT_TRUE(bench.results_for(3, 500ms).empty());
  EXPECT_TRUE(bench.results_for(4, 10ms).empty());
  EXPECT_EQ(a.backend.executions, 2);
}

TEST(AgentInProcess, AStopBeforeItsCommandMeansTheCommandNeverRuns) {
  test::StepBench bench(kStopUnknown);
  RunningAgent a(kStopUnknown);
  ASSERT_TRUE(bench.wait_for_agent("ip", msg::Role::kArm, 20s));
  ASSERT_TRUE(bench.stop("ip", msg::Role::kArm, 9));
  auto rs = bench.results_until_final(9, 10s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kCanceled);
  ASSERT_TRUE(bench.send(bench.command("ip", msg::Role::kArm, 9, "work")));
  rs = bench.results_until_final(9, 10s);
  ASSERT_FALSE(rs.empty());
  EXPECT_EQ(rs.back().state, msg::StepState::kCanceled);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(a.backend.executions, 0);
}

TEST(AgentInProcess, RefusesAnIncompleteConfiguration) {
  auto p = dds::Participant::create({.domain_id = kStopUnknown}).value();
  ScriptedBackend backend;
  auto no_robot = drivers::Agent::create({.robot_id = "", .role = msg::Role::kArm}, p, backend);
  ASSERT_FALSE(no_robot);
  EXPECT_EQ(no_robot.error().message, "agent: empty robot id");
  auto no_role = drivers::Agent::create({.robot_id = "r"}, p, backend);
  ASSERT_FALSE(no_role);
  EXPECT_EQ(no_role.error().message, "agent: no role");
}
