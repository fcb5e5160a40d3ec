// The server's journal (server/shell/journal.h): what a restarted server reads back.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "server/shell/journal.h"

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
    j->started(status("a", msg::RequestState::kAccepted));
    j->started(status("b", msg::RequestState::kAccepted));
    j->ended(status("a", msg::RequestState::kFailed, "step 3 failed: \"gripper\"\nslipped"));
    j->started(status("c", msg::RequestState::kAccepted));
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
    j->started(status("long-running", msg::RequestState::kAccepted));
    for (int i = 0; i < 5000; ++i) {
      const auto id = "r" + std::to_string(i);
      j->started(status(id, msg::RequestState::kAccepted));
      j->ended(status(id, msg::RequestState::kSucceeded));
      ASSERT_LE(j->lines(), 4 * (kept + 2) + 64 + 1) << i;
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
