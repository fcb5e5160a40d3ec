// Unit tests of the agent runtime's protocol decisions (no DDS).

#include <gtest/gtest.h>

#include "drivers/command_ledger.h"

using namespace kvp;
using drivers::CommandLedger;
using Verdict = CommandLedger::Verdict;
using Id = CommandLedger::Id;

namespace {

constexpr uint64_t kRun = 1;     // the issuing server run of most commands here
constexpr uint64_t kAgent = 77;  // this agent run

msg::StepCommand cmd(uint64_t id, std::string action = "pickUp",
                     msg::CommandKind kind = msg::CommandKind::kExecute, uint64_t run = kRun) {
  msg::StepCommand c;
  c.robot_id = "r";
  c.role = msg::Role::kArm;
  c.incarnation = run;
  c.command_id = id;
  c.kind = kind;
  c.request_id = "q";
  c.action = std::move(action);
  return c;
}

msg::StepResult result(uint64_t id, msg::StepState state, uint64_t run = kRun) {
  msg::StepResult r;
  r.request_id = "q";
  r.robot_id = "r";
  r.role = msg::Role::kArm;
  r.incarnation = run;
  r.command_id = id;
  r.state = state;
  return r;
}

const std::vector<std::string> kActions = {"pickUp", "putDown"};
const std::optional<Id> kIdle;
std::optional<Id> running(uint64_t id, uint64_t run = kRun) { return Id{run, id}; }

}  // namespace

TEST(CommandLedger, ANewCommandForAKnownActionExecutesWhenIdle) {
  CommandLedger ledger;
  EXPECT_EQ(ledger.decide(cmd(1), kIdle, kActions, kAgent).verdict, Verdict::kExecute);
}

TEST(CommandLedger, AnUnknownActionIsRejectedNamingWhatTheAgentExecutes) {
  CommandLedger ledger;
  const auto d = ledger.decide(cmd(1, "fly"), kIdle, kActions, kAgent);
  EXPECT_EQ(d.verdict, Verdict::kReject);
  EXPECT_EQ(d.reason, "unknown action 'fly' (this agent executes: pickUp, putDown)");
}

TEST(CommandLedger, ANewCommandWhileBusyIsRejected) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kRunning));
  const auto d = ledger.decide(cmd(2), running(1), kActions, kAgent);
  EXPECT_EQ(d.verdict, Verdict::kReject);
  EXPECT_EQ(d.reason, "busy with command 1 of server run 0000000000000001");
}

TEST(CommandLedger, ASeenCommandIsResentNeverExecuted) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kRunning));
  EXPECT_EQ(ledger.decide(cmd(1), running(1), kActions, kAgent).verdict, Verdict::kResend);
  ledger.record(result(1, msg::StepState::kSucceeded));
  EXPECT_EQ(ledger.decide(cmd(1), kIdle, kActions, kAgent).verdict, Verdict::kResend);
  ASSERT_NE(ledger.latest({kRun, 1}), nullptr);
  EXPECT_EQ(ledger.latest({kRun, 1})->state, msg::StepState::kSucceeded);
  // A rejected one stays rejected: its id is spent.
  ledger.record(result(2, msg::StepState::kRejected));
  EXPECT_EQ(ledger.decide(cmd(2), kIdle, kActions, kAgent).verdict, Verdict::kResend);
}

TEST(CommandLedger, StopStopsTheRunningCommandOnly) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kRunning));
  EXPECT_EQ(
      ledger.decide(cmd(1, "", msg::CommandKind::kStop), running(1), kActions, kAgent).verdict,
      Verdict::kStop);
  // A stop of another server run's command 1 does not stop this one.
  EXPECT_NE(
      ledger.decide(cmd(1, "", msg::CommandKind::kStop, 2), running(1), kActions, kAgent).verdict,
      Verdict::kStop);
  ledger.record(result(1, msg::StepState::kCanceled));
  // After the end: the latest result again.
  EXPECT_EQ(ledger.decide(cmd(1, "", msg::CommandKind::kStop), kIdle, kActions, kAgent).verdict,
            Verdict::kResend);
  // A stop for an id never seen: remembered as canceled so that it never runs later.
  const auto d = ledger.decide(cmd(9, "", msg::CommandKind::kStop), kIdle, kActions, kAgent);
  EXPECT_EQ(d.verdict, Verdict::kCancelUnknown);
  ledger.record(result(9, msg::StepState::kCanceled));
  EXPECT_EQ(ledger.decide(cmd(9), kIdle, kActions, kAgent).verdict, Verdict::kResend);
}

TEST(CommandLedger, AQueryNeverRunsACommand) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kSucceeded));
  EXPECT_EQ(ledger.decide(cmd(1, "", msg::CommandKind::kQuery), kIdle, kActions, kAgent).verdict,
            Verdict::kResend);
  // Never received: said so, and remembered, so that a late EXECUTE of it never runs.
  const auto d = ledger.decide(cmd(2, "pickUp", msg::CommandKind::kQuery), kIdle, kActions, kAgent);
  EXPECT_EQ(d.verdict, Verdict::kUnknownQuery);
  EXPECT_NE(d.reason.find("never received"), std::string::npos);
  ledger.record(result(2, msg::StepState::kRejected));
  EXPECT_EQ(ledger.decide(cmd(2), kIdle, kActions, kAgent).verdict, Verdict::kResend);
}

TEST(CommandLedger, ForgetsTheOldestBeyondItsCapacity) {
  CommandLedger ledger(3);
  for (uint64_t id = 1; id <= 4; ++id) ledger.record(result(id, msg::StepState::kSucceeded));
  EXPECT_EQ(ledger.size(), 3u);
  EXPECT_EQ(ledger.latest({kRun, 1}), nullptr);
  EXPECT_NE(ledger.latest({kRun, 4}), nullptr);
  // Updating an id does not count as a new one.
  ledger.record(result(4, msg::StepState::kFailed));
  EXPECT_EQ(ledger.size(), 3u);
  EXPECT_NE(ledger.latest({kRun, 2}), nullptr);
}

TEST(CommandLedger, TheSameIdOfAnotherServerRunIsANewCommandWhateverItsRequest) {
  // A restarted server counts command ids from 1 again, and its clients may reuse request ids:
  // only the incarnation tells the commands apart.
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kSucceeded, /*run=*/5));
  EXPECT_EQ(ledger.decide(cmd(1, "pickUp", msg::CommandKind::kExecute, 6), kIdle, kActions, kAgent)
                .verdict,
            Verdict::kExecute);
  EXPECT_EQ(ledger.decide(cmd(1, "pickUp", msg::CommandKind::kExecute, 5), kIdle, kActions, kAgent)
                .verdict,
            Verdict::kResend);
}

TEST(CommandLedger, ACommandForAnotherRunOfTheAgentIsRejected) {
  CommandLedger ledger;
  auto c = cmd(1);
  c.agent_incarnation = kAgent + 1;  // meant for this agent's predecessor
  const auto d = ledger.decide(c, kIdle, kActions, kAgent);
  EXPECT_EQ(d.verdict, Verdict::kReject);
  EXPECT_NE(d.reason.find("earlier run of this agent"), std::string::npos);
  c.agent_incarnation = kAgent;
  EXPECT_EQ(ledger.decide(c, kIdle, kActions, kAgent).verdict, Verdict::kExecute);
}
