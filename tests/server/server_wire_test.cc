// kvp-server as an in-process library object on real Cyclone DDS (loopback): what late joiners
// find on the wire while the server reuses the slots of finished requests (slot_ring.h).
// DDS domains 130-139.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>
#include <vector>

#include "idl/dds/typed.h"
#include "idl/msg/time.h"
#include "server/core/planning_core.h"
#include "server/shell/core_planner.h"
#include "server/shell/journal.h"
#include "server/shell/server.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

const std::string kDeploy = KVP_DEPLOY_DIR;

std::shared_ptr<const server::core::PlanningCore> force_core() {
  server::core::CoreConfig c;
  c.domains.push_back({"force_sensing",
                       kDeploy + "/domains/force_sensing.kvp",
                       {{"grasp", server::core::Role::kArm},
                        {"lift", server::core::Role::kForceSensor},
                        {"transferFast", server::core::Role::kArm},
                        {"transferUpright", server::core::Role::kArm},
                        {"putDown", server::core::Role::kArm}}});
  auto made = server::core::PlanningCore::create(c);
  if (!made) throw std::runtime_error(made.error());
  return std::make_shared<const server::core::PlanningCore>(std::move(*made));
}

msg::PlanRequest request(const std::string& id, msg::Mode mode) {
  msg::PlanRequest r;
  r.request_id = id;
  r.client_id = "wire-test";
  r.domain = "force_sensing";
  r.problem =
      "problem p for force_sensing\nobjects:\n  c1 : container\n  source target : table\n"
      "init:\n  K(handEmpty)\n  K(on(c1, source))\ngoal:\n  K(on(c1, target)) & K(handEmpty)\n";
  r.options.mode = mode;
  if (mode == msg::Mode::kPlanAndExecute) r.robot_ids = {"r1"};
  r.stamp = msg::now();
  return r;
}

// Latest status per request id seen by `reader` within `for_how_long`.
std::map<std::string, msg::ExecutionStatus> collect(dds::Reader<msg::ExecutionStatus>& reader,
                                                    std::chrono::milliseconds for_how_long) {
  std::map<std::string, msg::ExecutionStatus> seen;
  const auto until = std::chrono::steady_clock::now() + for_how_long;
  while (std::chrono::steady_clock::now() < until) {
    if (auto got = reader.take()) {
      for (auto& s : *got) {
        if (s.info.valid_data) seen[s.data.request_id] = s.data;
      }
    }
    std::this_thread::sleep_for(10ms);
  }
  return seen;
}

}  // namespace

TEST(ServerWire, LateJoinersGetLiveRequestsAndTheLastFinishedWhileSlotsAreReused) {
  server::ServerConfig config;
  config.dds.domain_id = 130;
  config.instances_kept = 1;  // keep one finished request beyond the one finishing
  config.robots = {"r1"};     // no agents: a request to execute on r1 stays live, waiting
  config.engine.robot_wait = 30.0;
  config.standby.claim_after = 0;  // alone on its domain: active at once
  auto srv = server::Server::create(config, std::make_shared<server::CorePlanner>(force_core()));
  ASSERT_TRUE(srv) << srv.error().message;
  (*srv)->start();

  auto participant = dds::Participant::create({.domain_id = 130});
  ASSERT_TRUE(participant);
  auto requests = dds::Writer<msg::PlanRequest>::create(*participant);
  auto statuses = dds::Reader<msg::ExecutionStatus>::create(*participant);
  ASSERT_TRUE(requests && statuses);

  std::map<std::string, uint32_t> slot_of;
  auto wait_for = [&](const std::string& id, bool terminal) {
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < until) {
      for (const auto& [rid, s] : collect(*statuses, 50ms)) {
        slot_of[rid] = s.slot;
        if (rid == id && msg::is_terminal(s.state) == terminal) return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(requests->write(request("live", msg::Mode::kPlanAndExecute)));
  ASSERT_TRUE(wait_for("live", false));
  const std::vector<std::string> done = {"done1", "done2", "done3", "done4", "done5", "done6"};
  for (const auto& id : done) {
    ASSERT_TRUE(requests->write(request(id, msg::Mode::kPlanOnly)));
    ASSERT_TRUE(wait_for(id, true)) << id;
  }
  // One live request + instances_kept + 1 finished: three keys for seven requests.
  EXPECT_EQ((*srv)->counters().slots.load(), 3u);
  for (const auto& id : done) EXPECT_NE(slot_of[id], slot_of["live"]) << id;

  // A late joiner finds the live request and the last finished ones; older finished requests
  // were replaced on their slots.
  auto late = dds::Participant::create({.domain_id = 130});
  ASSERT_TRUE(late);
  auto late_statuses = dds::Reader<msg::ExecutionStatus>::create(*late);
  ASSERT_TRUE(late_statuses);
  auto seen = collect(*late_statuses, 1500ms);
  ASSERT_TRUE(seen.contains("live"));
  EXPECT_FALSE(msg::is_terminal(seen["live"].state)) << static_cast<int>(seen["live"].state);
  for (const char* id : {"done5", "done6"}) {
    ASSERT_TRUE(seen.contains(id)) << id;
    EXPECT_EQ(seen[id].state, msg::RequestState::kSucceeded);
  }
  for (const char* id : {"done1", "done2", "done3", "done4"}) EXPECT_FALSE(seen.contains(id)) << id;
  EXPECT_EQ(seen.size(), 3u);

  (*srv)->stop();
}

TEST(ServerWire, ARestartedServerRemembersFromItsJournalAndNeverRunsARequestTwice) {
  const auto journal_path =
      (std::filesystem::temp_directory_path() / ("kvp-wire-journal-" + std::to_string(::getpid())))
          .string();
  std::filesystem::remove(journal_path);
  {
    // What a server killed mid-run left: one request finished, one running.
    auto j = server::Journal::open(journal_path, 100);
    ASSERT_TRUE(j) << j.error();
    msg::ExecutionStatus done;
    done.request_id = "done-before";
    done.client_id = "wire-test";
    done.revision = 1;
    done.state = msg::RequestState::kAccepted;
    j->progress(done, nullptr);
    done.state = msg::RequestState::kSucceeded;
    j->ended(done);
    msg::ExecutionStatus running = done;
    running.request_id = "was-running";
    running.state = msg::RequestState::kAccepted;
    j->progress(running, nullptr);
  }
  server::ServerConfig config;
  config.dds.domain_id = 131;
  config.journal = journal_path;
  config.standby.claim_after = 0;
  auto srv = server::Server::create(config, std::make_shared<server::CorePlanner>(force_core()));
  ASSERT_TRUE(srv) << srv.error().message;
  (*srv)->start();
  // The journal is acted on when the server becomes active (at its first round, here).
  for (int i = 0; i < 200 && !(*srv)->counters().active.load(); ++i) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE((*srv)->counters().active.load());
  EXPECT_EQ((*srv)->counters().recovered.load(), 1u);
  EXPECT_EQ((*srv)->counters().interrupted.load(), 1u);

  auto participant = dds::Participant::create({.domain_id = 131});
  ASSERT_TRUE(participant);
  auto statuses = dds::Reader<msg::ExecutionStatus>::create(*participant);
  auto requests = dds::Writer<msg::PlanRequest>::create(*participant);
  ASSERT_TRUE(statuses && requests);
  auto seen = collect(*statuses, 1500ms);
  ASSERT_TRUE(seen.contains("done-before"));
  EXPECT_EQ(seen["done-before"].state, msg::RequestState::kSucceeded);
  ASSERT_TRUE(seen.contains("was-running"));
  EXPECT_EQ(seen["was-running"].state, msg::RequestState::kAborted);
  EXPECT_NE(seen["was-running"].reason.find("no request to resume"), std::string::npos)
      << seen["was-running"].reason;

  // A client's writer still offers the finished request: the server hears it and ignores it.
  ASSERT_TRUE(requests->write(request("done-before", msg::Mode::kPlanOnly)));
  const auto until = std::chrono::steady_clock::now() + 10s;
  while ((*srv)->counters().requests.load() < 1 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ((*srv)->counters().requests.load(), 1u);
  ASSERT_TRUE(requests->write(request("new", msg::Mode::kPlanOnly)));
  std::map<std::string, std::vector<msg::RequestState>> states;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end &&
         (states["new"].empty() || !msg::is_terminal(states["new"].back()))) {
    if (auto got = statuses->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data) states[s.data.request_id].push_back(s.data.state);
      }
    }
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_FALSE(states["new"].empty());
  EXPECT_EQ(states["new"].back(), msg::RequestState::kSucceeded);
  // Offered again (idempotent re-delivery: its outcome, SUCCEEDED), never run again (no
  // ACCEPTED, PLANNING, ...).
  for (auto state : states["done-before"]) {
    EXPECT_EQ(state, msg::RequestState::kSucceeded) << "the finished request was run again";
  }
  (*srv)->stop();

  // The journal now holds all three as ended.
  server::Journal::Recovered r;
  auto j = server::Journal::open(journal_path, 100, &r);
  ASSERT_TRUE(j) << j.error();
  EXPECT_TRUE(r.interrupted.empty());
  std::map<std::string, msg::RequestState> ended;
  for (const auto& s : r.ended) ended[s.request_id] = s.state;
  EXPECT_EQ(ended["done-before"], msg::RequestState::kSucceeded);
  EXPECT_EQ(ended["was-running"], msg::RequestState::kAborted);
  EXPECT_EQ(ended["new"], msg::RequestState::kSucceeded);
  std::filesystem::remove(journal_path);
}
