// Integration tests of the DDS layer: real Cyclone DDS traffic in one process and between two
// processes over loopback.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <thread>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "idl/msg/convert.h"
#include "idl/msg/validate.h"
#include "process.h"
#include "samples.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

// Each test uses its own DDS domain id so ctest may run them in parallel.
enum Domain : uint32_t {
  kInProcess = 11,
  kFromPeer = 12,
  kToPeer = 13,
  kLateJoiner = 14,
  kLiveliness = 15,
  kInvalid = 16,
  kTwoParticipants = 17,
};

// Takes from `reader` until `pred` holds for a sample or the timeout passes.
template <class M, class Pred>
std::optional<M> take_until(dds::Reader<M>& reader, Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    auto samples = reader.take();
    if (samples) {
      for (auto& s : *samples) {
        if (s.info.valid_data && pred(s.data)) return s.data;
      }
    }
    std::this_thread::sleep_for(5ms);
  }
  return std::nullopt;
}

std::string peer_path() { return KVP_IDL_PEER; }

}  // namespace

TEST(InProcess, WriterToReader) {
  auto p = dds::Participant::create({.domain_id = kInProcess});
  ASSERT_TRUE(p) << p.error().message;
  auto w = dds::Writer<msg::Plan>::create(*p);
  auto r = dds::Reader<msg::Plan>::create(*p);
  ASSERT_TRUE(w && r);
  ASSERT_TRUE(w->write(test::sample_plan("in-process")));
  auto got = take_until(
      *r, [](const msg::Plan& m) { return m.request_id == "in-process"; }, 5s);
  ASSERT_TRUE(got);
  EXPECT_EQ(*got, test::sample_plan("in-process"));
}

TEST(InProcess, WriterRefusesInvalidSamples) {
  auto p = dds::Participant::create({.domain_id = kInProcess});
  ASSERT_TRUE(p);
  auto w = dds::Writer<msg::Cancel>::create(*p);
  ASSERT_TRUE(w);
  auto ok = w->write(test::sample_cancel(""));
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("cancel.request_id"), std::string::npos);
}

TEST(InProcess, TwoParticipantsShareADomain) {
  auto a = dds::Participant::create({.domain_id = kTwoParticipants});
  auto b = dds::Participant::create({.domain_id = kTwoParticipants});
  ASSERT_TRUE(a && b);
  auto w = dds::Writer<msg::Cancel>::create(*a);
  auto r = dds::Reader<msg::Cancel>::create(*b);
  ASSERT_TRUE(w && r);
  ASSERT_TRUE(w->write(test::sample_cancel("shared")));
  EXPECT_TRUE(take_until(
      *r, [](const msg::Cancel& m) { return m.request_id == "shared"; }, 5s));
}

TEST(MultiProcess, ReceivesEveryTopicFromAnotherProcess) {
  auto p = dds::Participant::create({.domain_id = kFromPeer});
  ASSERT_TRUE(p);
  auto r1 = dds::Reader<msg::WorldState>::create(*p).value();
  auto r2 = dds::Reader<msg::PlanRequest>::create(*p).value();
  auto r3 = dds::Reader<msg::Plan>::create(*p).value();
  auto r4 = dds::Reader<msg::StepCommand>::create(*p).value();
  auto r5 = dds::Reader<msg::StepResult>::create(*p).value();
  auto r6 = dds::Reader<msg::ExecutionStatus>::create(*p).value();
  auto r7 = dds::Reader<msg::AgentStatus>::create(*p).value();
  auto r8 = dds::Reader<msg::Cancel>::create(*p).value();
  auto peer = test::ChildProcess::spawn({peer_path(), "publish", std::to_string(kFromPeer), "k"});
  ASSERT_TRUE(peer);
  const auto key = [](auto field) { return [field](const auto& m) { return m.*field == "k"; }; };
  const auto t = 15s;
  EXPECT_EQ(take_until(r1, key(&msg::WorldState::source_id), t), test::sample_world("k"));
  EXPECT_EQ(take_until(r2, key(&msg::PlanRequest::request_id), t), test::sample_request("k"));
  EXPECT_EQ(take_until(
                r3, [](const msg::Plan& m) { return m.revision == 2; }, t),
            test::sample_plan("k", 2));
  EXPECT_EQ(take_until(r4, key(&msg::StepCommand::robot_id), t), test::sample_command("k"));
  EXPECT_EQ(take_until(r5, key(&msg::StepResult::robot_id), t), test::sample_result("k"));
  EXPECT_EQ(take_until(r6, key(&msg::ExecutionStatus::request_id), t), test::sample_status("k"));
  EXPECT_EQ(take_until(r7, key(&msg::AgentStatus::robot_id), t), test::sample_agent("k"));
  EXPECT_EQ(take_until(r8, key(&msg::Cancel::request_id), t), test::sample_cancel("k"));
}

TEST(MultiProcess, SendsEveryTopicToAnotherProcessAndBack) {
  auto p = dds::Participant::create({.domain_id = kToPeer});
  ASSERT_TRUE(p);
  auto peer = test::ChildProcess::spawn({peer_path(), "echo", std::to_string(kToPeer)});
  ASSERT_TRUE(peer);
  ASSERT_TRUE(peer->wait_for_line("echoing", 10s));
  auto w1 = dds::Writer<msg::WorldState>::create(*p).value();
  auto w2 = dds::Writer<msg::PlanRequest>::create(*p).value();
  auto w3 = dds::Writer<msg::Plan>::create(*p).value();
  auto w4 = dds::Writer<msg::StepCommand>::create(*p).value();
  auto w5 = dds::Writer<msg::StepResult>::create(*p).value();
  auto w6 = dds::Writer<msg::ExecutionStatus>::create(*p).value();
  auto w7 = dds::Writer<msg::AgentStatus>::create(*p).value();
  auto w8 = dds::Writer<msg::Cancel>::create(*p).value();
  auto r1 = dds::Reader<msg::WorldState>::create(*p).value();
  auto r2 = dds::Reader<msg::PlanRequest>::create(*p).value();
  auto r3 = dds::Reader<msg::Plan>::create(*p).value();
  auto r4 = dds::Reader<msg::StepCommand>::create(*p).value();
  auto r5 = dds::Reader<msg::StepResult>::create(*p).value();
  auto r6 = dds::Reader<msg::ExecutionStatus>::create(*p).value();
  auto r7 = dds::Reader<msg::AgentStatus>::create(*p).value();
  auto r8 = dds::Reader<msg::Cancel>::create(*p).value();
  // Volatile topics: the peer's readers must be matched before writing. Each of our writers
  // matches our own reader and the peer's: wait for two.
  for (bool ok :
       {w4.wait_for_readers(2, 10s), w5.wait_for_readers(2, 10s), w7.wait_for_readers(2, 10s)}) {
    ASSERT_TRUE(ok);
  }
  const std::string to = "to-peer/x", from = "from-peer/x";
  ASSERT_TRUE(w1.write(test::sample_world(to)));
  ASSERT_TRUE(w2.write(test::sample_request(to)));
  ASSERT_TRUE(w3.write(test::sample_plan(to)));
  ASSERT_TRUE(w4.write(test::sample_command(to)));
  ASSERT_TRUE(w5.write(test::sample_result(to)));
  ASSERT_TRUE(w6.write(test::sample_status(to)));
  ASSERT_TRUE(w7.write(test::sample_agent(to)));
  ASSERT_TRUE(w8.write(test::sample_cancel(to)));
  const auto key = [&](auto field) {
    return [&, field](const auto& m) { return m.*field == from; };
  };
  const auto t = 15s;
  EXPECT_EQ(take_until(r1, key(&msg::WorldState::source_id), t), test::sample_world(from));
  EXPECT_EQ(take_until(r2, key(&msg::PlanRequest::request_id), t), test::sample_request(from));
  EXPECT_EQ(take_until(r3, key(&msg::Plan::request_id), t), test::sample_plan(from));
  EXPECT_EQ(take_until(r4, key(&msg::StepCommand::robot_id), t), test::sample_command(from));
  EXPECT_EQ(take_until(r5, key(&msg::StepResult::robot_id), t), test::sample_result(from));
  EXPECT_EQ(take_until(r6, key(&msg::ExecutionStatus::request_id), t), test::sample_status(from));
  EXPECT_EQ(take_until(r7, key(&msg::AgentStatus::robot_id), t), test::sample_agent(from));
  EXPECT_EQ(take_until(r8, key(&msg::Cancel::request_id), t), test::sample_cancel(from));
}

TEST(MultiProcess, LateJoiningReaderGetsTheLastPlan) {
  auto p = dds::Participant::create({.domain_id = kLateJoiner});
  ASSERT_TRUE(p);
  auto peer =
      test::ChildProcess::spawn({peer_path(), "publish-plan", std::to_string(kLateJoiner), "late"});
  ASSERT_TRUE(peer);
  ASSERT_TRUE(peer->wait_for_line("published", 20s));
  // Created after the peer wrote revisions 1 and 2: transient-local history (depth 1) delivers
  // the last revision only.
  auto r = dds::Reader<msg::Plan>::create(*p).value();
  auto got = take_until(
      r, [](const msg::Plan& m) { return m.request_id == "late"; }, 10s);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->revision, 2u);
  EXPECT_EQ(*got, test::sample_plan("late", 2));
  std::this_thread::sleep_for(200ms);
  auto more = r.take().value();
  for (const auto& s : more) EXPECT_NE(s.data.revision, 1u);
}

TEST(MultiProcess, ReaderIsToldWhenAKilledWritersLivelinessIsLost) {
  auto p = dds::Participant::create({.domain_id = kLiveliness});
  ASSERT_TRUE(p);
  auto r = dds::Reader<msg::AgentStatus>::create(*p).value();
  auto ws = dds::WaitSet::create(*p).value();
  ASSERT_TRUE(ws.attach_reader(r.handle(), 1));
  auto peer =
      test::ChildProcess::spawn({peer_path(), "heartbeat", std::to_string(kLiveliness), "robot"});
  ASSERT_TRUE(peer);
  ASSERT_TRUE(take_until(
      r, [](const msg::AgentStatus& m) { return m.robot_id == "robot"; }, 15s));
  ASSERT_EQ(r.liveliness().value().alive_count, 1u);

  peer->kill(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  bool lost = false;
  while (!lost && std::chrono::steady_clock::now() - killed < 10s) {
    (void)ws.wait(100ms);  // the reader's status condition wakes us on the liveliness change
    (void)r.take();
    lost = r.liveliness().value().alive_count == 0;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  ASSERT_TRUE(lost) << "liveliness still alive 10 s after the writer was killed";
  // The lease is kAgentLease; allow scheduling slack on a loaded 2-core machine.
  EXPECT_LT(seconds, msg::kAgentLease + 2.0);
  RecordProperty("liveliness_lost_after_s", std::to_string(seconds));
}

TEST(MultiProcess, InvalidSamplesAreRejectedByTheReceiverAndTheRestGetsThrough) {
  auto p = dds::Participant::create({.domain_id = kInvalid});
  ASSERT_TRUE(p);
  auto plans = dds::Reader<msg::Plan>::create(*p).value();
  auto commands = dds::Reader<msg::StepCommand>::create(*p).value();
  auto peer = test::ChildProcess::spawn({peer_path(), "invalid", std::to_string(kInvalid), "inv"});
  ASSERT_TRUE(peer);
  auto good = take_until(
      plans, [](const msg::Plan& m) { return m.request_id == "inv/good"; }, 15s);
  ASSERT_TRUE(good);
  EXPECT_EQ(plans.rejected(), 2u);  // bad role enum, bad status enum
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (commands.rejected() < 1 && std::chrono::steady_clock::now() < end) {
    (void)commands.take();
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(commands.rejected(), 1u);  // empty robot id
}
