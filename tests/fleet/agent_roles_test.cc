// kvp-agent hosting several roles of one robot in one process (drivers/README.md, "One process
// per role, or one per robot"): every role serves under its own (robot, role) instance with its
// own incarnation, and SIGTERM shuts all of them down cleanly. DDS domain 212.

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "command.h"
#include "idl/dds/participant.h"
#include "idl/dds/typed.h"
#include "process.h"

namespace kvp::test {
namespace {

using namespace std::chrono_literals;
const std::string kScenario = std::string(KVP_DEPLOY_DIR) + "/scenarios/force_sensing.yaml";

TEST(FleetAgent, OneProcessServesEveryRoleAndShutsThemAllDown) {
  auto participant = dds::Participant::create({.domain_id = 212});
  ASSERT_TRUE(participant);
  auto reader = dds::Reader<msg::AgentStatus>::create(*participant);
  ASSERT_TRUE(reader);
  auto agent = ChildProcess::spawn({KVP_AGENT_BIN, "--scenario", kScenario, "--robot", "lwr1",
                                    "--role", "arm,force", "--speed", "100", "--domain-id", "212",
                                    "--log-level", "warn"});
  ASSERT_TRUE(agent);
  ASSERT_TRUE(agent->wait_for_line("kvp-agent ready lwr1/arm lwr1/force", 30s)) << agent->output();
  std::map<msg::Role, uint64_t> incarnation;
  std::map<msg::Role, msg::AgentState> last;
  std::set<msg::Role> disposed;
  auto drain = [&] {
    while (true) {
      auto samples = reader->take(64);
      if (!samples || samples->empty()) return;
      for (const auto& s : *samples) {
        // The dispose may mark the last (valid) sample or come as an invalid one.
        if (s.info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED) disposed.insert(s.data.role);
        if (!s.info.valid_data) continue;
        EXPECT_EQ(s.data.robot_id, "lwr1");
        incarnation[s.data.role] = s.data.agent_incarnation;
        last[s.data.role] = s.data.state;
      }
    }
  };
  for (int i = 0; i < 200 && incarnation.size() < 2; ++i) {
    drain();
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(incarnation.size(), 2u) << "both roles must heartbeat";
  EXPECT_TRUE(incarnation.contains(msg::Role::kArm));
  EXPECT_TRUE(incarnation.contains(msg::Role::kForceSensor));
  EXPECT_NE(incarnation[msg::Role::kArm], incarnation[msg::Role::kForceSensor])
      << "each role is its own agent run";
  agent->kill(15);
  EXPECT_EQ(agent->wait(20s), 0);
  for (int i = 0; i < 100 && disposed.size() < 2; ++i) {
    drain();
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(disposed.size(), 2u) << "SIGTERM must dispose both AgentStatus instances";
  EXPECT_EQ(last[msg::Role::kArm], msg::AgentState::kShutdown);
  EXPECT_EQ(last[msg::Role::kForceSensor], msg::AgentState::kShutdown);
}

TEST(FleetAgent, RefusesARoleGivenTwice) {
  const auto run = run_command(fmt::format(
      "{} --scenario {} --robot lwr1 --role arm,arm --domain-id 212", KVP_AGENT_BIN, kScenario));
  EXPECT_EQ(run.status, 2) << run.out;
  EXPECT_NE(run.out.find("given twice"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace kvp::test
