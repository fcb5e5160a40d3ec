// Unit tests of the agent runtime's protocol decisions (no DDS).

#include <gtest/gtest.h>

#include "drivers/command_ledger.h"

using namespace kvp;
using drivers::CommandLedger;
using Verdict = CommandLedger::Verdict;

namespace {

msg::StepCommand cmd(uint64_t id, std::string action = "pickUp",
                     msg::CommandKind kind = msg::CommandKind::kExecute) {
  msg::StepCommand c;
  c.robot_id = "r";
  c.role = msg::Role::kArm;
  c.command_id = id;
  c.kind = kind;
  c.request_id = "q";
  c.action = std::move(action);
  return c;
}

msg::StepResult result(uint64_t id, msg::StepState state, std::string request = "q") {
  msg::StepResult r;
  r.request_id = std::move(request);
  r.robot_id = "r";
  r.role = msg::Role::kArm;
  r.command_id = id;
  r.state = state;
  return r;
}

const std::vector<std::string> kActions = {"pickUp", "putDown"};

}  // namespace

TEST(CommandLedger, ANewCommandForAKnownActionExecutesWhenIdle) {
  CommandLedger ledger;
  EXPECT_EQ(ledger.decide(cmd(1), 0, kActions).verdict, Verdict::kExecute);
}

TEST(CommandLedger, AnUnknownActionIsRejectedNamingWhatTheAgentExecutes) {
  CommandLedger ledger;
  const auto d = ledger.decide(cmd(1, "fly"), 0, kActions);
  EXPECT_EQ(d.verdict, Verdict::kReject);
  EXPECT_EQ(d.reason, "unknown action 'fly' (this agent executes: pickUp, putDown)");
}

TEST(CommandLedger, ANewCommandWhileBusyIsRejected) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kRunning));
  const auto d = ledger.decide(cmd(2), 1, kActions);
  EXPECT_EQ(d.verdict, Verdict::kReject);
  EXPECT_EQ(d.reason, "busy with command 1");
}

TEST(CommandLedger, ASeenCommandIsResentNeverExecuted) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kRunning));
  EXPECT_EQ(ledger.decide(cmd(1), 1, kActions).verdict, Verdict::kResend);  // while running
  ledger.record(result(1, msg::StepState::kSucceeded));
  EXPECT_EQ(ledger.decide(cmd(1), 0, kActions).verdict, Verdict::kResend);  // after the end
  ASSERT_NE(ledger.latest("q", 1), nullptr);
  EXPECT_EQ(ledger.latest("q", 1)->state, msg::StepState::kSucceeded);
  // A rejected one stays rejected: its id is spent.
  ledger.record(result(2, msg::StepState::kRejected));
  EXPECT_EQ(ledger.decide(cmd(2), 0, kActions).verdict, Verdict::kResend);
}

TEST(CommandLedger, StopStopsTheRunningCommandOnly) {
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kRunning));
  EXPECT_EQ(ledger.decide(cmd(1, "", msg::CommandKind::kStop), 1, kActions).verdict,
            Verdict::kStop);
  ledger.record(result(1, msg::StepState::kCanceled));
  // After the end: the latest result again.
  EXPECT_EQ(ledger.decide(cmd(1, "", msg::CommandKind::kStop), 0, kActions).verdict,
            Verdict::kResend);
  // A stop for an id never seen: remembered as canceled so that it never runs later.
  const auto d = ledger.decide(cmd(9, "", msg::CommandKind::kStop), 0, kActions);
  EXPECT_EQ(d.verdict, Verdict::kCancelUnknown);
  ledger.record(result(9, msg::StepState::kCanceled));
  EXPECT_EQ(ledger.decide(cmd(9), 0, kActions).verdict, Verdict::kResend);
}

TEST(CommandLedger, ForgetsTheOldestBeyondItsCapacity) {
  CommandLedger ledger(3);
  for (uint64_t id = 1; id <= 4; ++id) ledger.record(result(id, msg::StepState::kSucceeded));
  EXPECT_EQ(ledger.size(), 3u);
  EXPECT_EQ(ledger.latest("q", 1), nullptr);
  EXPECT_NE(ledger.latest("q", 4), nullptr);
  // Updating an id does not count as a new one.
  ledger.record(result(4, msg::StepState::kFailed));
  EXPECT_EQ(ledger.size(), 3u);
  EXPECT_NE(ledger.latest("q", 2), nullptr);
}

TEST(CommandLedger, TheSameIdOfAnotherRequestIsANewCommand) {
  // A restarted server counts command ids from 1 again, for requests with new ids.
  CommandLedger ledger;
  ledger.record(result(1, msg::StepState::kSucceeded, "old-request"));
  EXPECT_EQ(ledger.decide(cmd(1), 0, kActions).verdict, Verdict::kExecute);  // request "q"
  auto again = cmd(1);
  again.request_id = "old-request";
  EXPECT_EQ(ledger.decide(again, 0, kActions).verdict, Verdict::kResend);
}
