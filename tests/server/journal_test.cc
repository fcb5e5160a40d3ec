// The server's journal (server/shell/journal.h): what a restarted server reads back.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "server/shell/journal.h"
#include "server/shell/resume_json.h"

using namespace kvp;
using server::Journal;

namespace {

struct TempFile {
  std::string path;
  explicit TempFile(const std::string& name)
      : path((std::filesystem::temp_directory_path() /
              (name + "-" + std::to_string(::getpid()) + ".jsonl"))
                 .string()) {
    std::filesystem::remove(path);
  }
  ~TempFile() { std::filesystem::remove(path); }
};

msg::ExecutionStatus status(const std::string& id, msg::RequestState state,
                            const std::string& reason = "") {
  msg::ExecutionStatus s;
  s.request_id = id;
  s.client_id = "cl";
  s.state = state;
  s.revision = 2;
  s.reason = reason;
  return s;
}

size_t line_count(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  for (std::string l; std::getline(in, l);) n += !l.empty();
  return n;
}

}  // namespace

TEST(Journal, ARestartFindsTheFinishedAndTheInterruptedRequests) {
  TempFile f("journal-restart");
  {
    auto j = Journal::open(f.path, 10);
    ASSERT_TRUE(j) << j.error();
    j->progress(status("a", msg::RequestState::kAccepted), nullptr);
    j->progress(status("b", msg::RequestState::kAccepted), nullptr);
    j->ended(status("a", msg::RequestState::kFailed, "step 3 failed: \"gripper\"\nslipped"));
    j->progress(status("c", msg::RequestState::kAccepted), nullptr);
    // The server is killed here: b and c never end.
  }
  Journal::Recovered r;
  auto j = Journal::open(f.path, 10, &r);
  ASSERT_TRUE(j) << j.error();
  ASSERT_EQ(r.ended.size(), 1u);
  EXPECT_EQ(r.ended[0].request_id, "a");
  EXPECT_EQ(r.ended[0].client_id, "cl");
  EXPECT_EQ(r.ended[0].state, msg::RequestState::kFailed);
  EXPECT_EQ(r.ended[0].revision, 2u);
  EXPECT_EQ(r.ended[0].reason, "step 3 failed: \"gripper\"\nslipped");
  ASSERT_EQ(r.interrupted.size(), 2u);
  EXPECT_EQ(r.interrupted[0].request_id, "b");
  EXPECT_EQ(r.interrupted[1].request_id, "c");
  EXPECT_EQ(r.skipped_lines, 0u);
}

TEST(Journal, ATornLastLineIsSkippedAndTheRestIsKept) {
  TempFile f("journal-torn");
  {
    auto j = Journal::open(f.path, 10);
    ASSERT_TRUE(j);
    j->ended(status("done", msg::RequestState::kSucceeded));
  }
  {
    std::ofstream out(f.path, std::ios::app);
    out << R"({"event":"ended","request_id":"half)";  // no newline: the crash came mid-write
  }
  Journal::Recovered r;
  auto j = Journal::open(f.path, 10, &r);
  ASSERT_TRUE(j);
  EXPECT_EQ(r.skipped_lines, 1u);
  ASSERT_EQ(r.ended.size(), 1u);
  EXPECT_EQ(r.ended[0].request_id, "done");
  EXPECT_EQ(line_count(f.path), 1u);  // rewritten without the torn line
}

TEST(Journal, TheFileStaysBoundedWhileRequestsComeAndGo) {
  TempFile f("journal-bounded");
  const size_t kept = 20;
  {
    auto j = Journal::open(f.path, kept);
    ASSERT_TRUE(j);
    j->progress(status("long-running", msg::RequestState::kAccepted), nullptr);
    for (int i = 0; i < 5000; ++i) {
      const auto id = "r" + std::to_string(i);
      j->progress(status(id, msg::RequestState::kAccepted), nullptr);
      j->ended(status(id, msg::RequestState::kSucceeded));
      ASSERT_LE(j->lines(), 4 * (kept + 8 * 2) + 64 + 1) << i;
    }
  }
  Journal::Recovered r;
  auto j = Journal::open(f.path, kept, &r);
  ASSERT_TRUE(j);
  ASSERT_EQ(r.ended.size(), kept);  // the last `kept`, oldest first
  EXPECT_EQ(r.ended.front().request_id, "r4980");
  EXPECT_EQ(r.ended.back().request_id, "r4999");
  ASSERT_EQ(r.interrupted.size(), 1u);  // survived every rewrite
  EXPECT_EQ(r.interrupted[0].request_id, "long-running");
  EXPECT_EQ(line_count(f.path), kept + 1);
}

TEST(Journal, AnUnwritablePlaceIsAnErrorNamingTheFile) {
  auto j = Journal::open("/nonexistent-dir/journal.jsonl", 10);
  ASSERT_FALSE(j);
  EXPECT_NE(j.error().find("/nonexistent-dir/journal.jsonl"), std::string::npos) << j.error();
}

namespace {

// A random resumable status and request (seeded): strings with quotes, newlines and bytes
// beyond ASCII, every outcome kind, several revisions.
std::string random_text(std::mt19937& rng, size_t max) {
  // Valid UTF-8 only: the wire rejects anything else before it could reach the journal.
  static const std::vector<std::string> alphabet = {
      "a", "b", " ",  "X",  "_",  "-",  "(",        ")",           "[",
      ",", ".", "\"", "\\", "\n", "\t", "\xc3\xa9", "\xe2\x82\xac"};
  std::string out;
  const size_t n = rng() % (max + 1);
  for (size_t i = 0; i < n; ++i) out += alphabet[rng() % alphabet.size()];
  return out;
}

msg::Outcome random_outcome(std::mt19937& rng) {
  msg::Outcome o;
  o.kind = static_cast<msg::OutcomeKind>(rng() % 3);
  if (o.kind == msg::OutcomeKind::kBool) o.flag = rng() % 2;
  if (o.kind == msg::OutcomeKind::kValue) o.value = random_text(rng, 8);
  return o;
}

msg::ExecutionStatus random_resumable(std::mt19937& rng, const std::string& id) {
  msg::ExecutionStatus s = status(id, msg::RequestState::kExecuting, random_text(rng, 40));
  s.slot = rng() % 1000;
  s.server_incarnation = (static_cast<uint64_t>(rng()) << 32) | rng();
  s.robot_id = random_text(rng, 10);
  s.queue_position = rng() % 3;
  const size_t steps = rng() % 12;
  for (size_t i = 0; i < steps; ++i) {
    msg::ExecutedStep e;
    e.revision = static_cast<uint32_t>(1 + rng() % 3);
    e.step_id = static_cast<uint32_t>(rng() % 40);
    e.action = random_text(rng, 12);
    e.arguments = {random_text(rng, 6), random_text(rng, 6)};
    e.sensed = random_text(rng, 20);
    e.outcome = random_outcome(rng);
    e.robot_id = random_text(rng, 8);
    e.role = static_cast<msg::Role>(rng() % 4);
    e.start = {static_cast<int32_t>(rng() % 100000), static_cast<uint32_t>(rng() % 1000000000u)};
    e.end = {static_cast<int32_t>(rng() % 100000), static_cast<uint32_t>(rng() % 1000000000u)};
    e.state = static_cast<msg::NodeState>(1 + rng() % 3);
    s.executed.push_back(std::move(e));
  }
  if (rng() % 2) {
    s.in_flight = {(static_cast<uint64_t>(rng()) << 32) | rng(),
                   1 + rng() % 1000,
                   rng(),
                   static_cast<uint32_t>(rng() % 40),
                   static_cast<msg::Role>(rng() % 4),
                   random_text(rng, 12),
                   {random_text(rng, 6)},
                   random_text(rng, 10),
                   {static_cast<int32_t>(rng() % 100000), 5}};
  }
  s.effects = {{random_text(rng, 10), (static_cast<uint64_t>(rng()) << 32) | rng()}};
  s.branches = {
      {static_cast<uint32_t>(rng() % 40), random_outcome(rng), static_cast<uint32_t>(rng() % 4)}};
  s.replans_left = rng() % 5;
  return s;
}

}  // namespace

TEST(Journal, AnInterruptedRequestComesBackWithItsRequestAndItsLastProgress) {
  TempFile f("journal-progress");
  std::mt19937 rng(20261217u);
  std::vector<msg::ExecutionStatus> last;
  std::vector<msg::PlanRequest> requests;
  {
    auto j = Journal::open(f.path, 10);
    ASSERT_TRUE(j);
    for (int i = 0; i < 20; ++i) {
      msg::PlanRequest r;
      r.request_id = "req" + std::to_string(i);
      r.client_id = "cl";
      r.slot = i;
      r.robot_ids = {random_text(rng, 6)};
      r.domain = random_text(rng, 10);
      r.problem = random_text(rng, 200);
      r.goal = random_text(rng, 20);
      r.options = {0.5 * (rng() % 10), msg::Mode::kPlanAndExecute,
                   static_cast<uint32_t>(rng() % 4)};
      r.options.ignore_world = rng() % 2 == 0;
      r.stamp = {static_cast<int32_t>(rng() % 100000), 7};
      requests.push_back(r);
      msg::ExecutionStatus s;
      for (int k = 0; k < 3; ++k) {  // progress replaces earlier progress
        s = random_resumable(rng, r.request_id);
        j->progress(s, &r);
      }
      last.push_back(s);
    }
  }
  Journal::Recovered r;
  auto j = Journal::open(f.path, 10, &r);
  ASSERT_TRUE(j);
  EXPECT_EQ(r.skipped_lines, 0u);
  ASSERT_EQ(r.interrupted.size(), 20u);
  ASSERT_EQ(r.interrupted_requests.size(), 20u);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < requests.size(); ++i) index[requests[i].request_id] = i;
  for (size_t k = 0; k < r.interrupted.size(); ++k) {
    const auto& got = r.interrupted[k];
    const size_t i = index.at(got.request_id);
    auto want = last[i];
    want.stamp = {};  // not journaled: resuming does not need them
    want.progress = 0;
    EXPECT_EQ(got, want) << got.request_id;
    ASSERT_TRUE(r.interrupted_requests[k]);
    EXPECT_EQ(*r.interrupted_requests[k], requests[i]);
  }
}

// A restarted server claims above the epoch its dead predecessor held (server/shell/
// leadership.h): the journal keeps the latest claim through the rewrites that bound it.
TEST(Journal, TheLastClaimedEpochComesBackAfterRewrites) {
  TempFile f("journal-epoch");
  {
    Journal::Recovered r;
    auto j = Journal::open(f.path, 5, &r);
    ASSERT_TRUE(j);
    EXPECT_EQ(r.epoch, 0);  // nothing claimed yet
    j->claimed(41);
    j->claimed(42);
    for (int i = 0; i < 500; ++i) {  // several rewrites
      const auto id = "r" + std::to_string(i);
      j->progress(status(id, msg::RequestState::kAccepted), nullptr);
      j->ended(status(id, msg::RequestState::kSucceeded));
    }
  }
  Journal::Recovered r;
  auto j = Journal::open(f.path, 5, &r);
  ASSERT_TRUE(j);
  EXPECT_EQ(r.epoch, 42);
  EXPECT_EQ(r.skipped_lines, 0u);
  EXPECT_EQ(r.ended.size(), 5u);
}
