// Standby servers on real processes (issue 14): several kvp-server runs on one domain, exactly
// one active; the active one SIGKILLed mid-step; a single server restarted from its journal.
// Evidence is the agents' execution logs (every step each agent started, by server run) and
// the request's outcome against the simulator's truth; two standbys in turn; 10 % loss. DDS
// domains 190-199.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <regex>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "fleet.h"
#include "force_sensing_expect.h"
#include "idl/dds/typed.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

struct Scenario {
  std::string name, robot;
  std::vector<std::string> roles;
  std::string domain, problem;
};

Scenario force_sensing() {
  return {"force_sensing", "lwr1", {"arm", "force"}, "force_sensing", "force-03.kvp"};
}
Scenario mobile_manipulation() {
  return {"mobile_manipulation",
          "robotino1",
          {"base", "arm"},
          "mobile_manipulation",
          "stacking-03.kvp"};
}

test::FleetOptions options(uint32_t domain, const Scenario& s, bool journal = false) {
  return {.domain = domain,
          .scenario = s.name,
          .robot = s.robot,
          .roles = s.roles,
          .speed = 50,
          .journal = journal};
}

std::string describe(const client::Result<client::Outcome>& o) {
  if (!o) return "error: " + o.error().message;
  return fmt::format("{}: {}", static_cast<int>(o->state), o->reason);
}

// The seconds a server's log says it took over after the active one was seen gone.
std::optional<double> takeover_seconds(const std::string& log) {
  std::smatch m;
  static const std::regex re(R"(took over ([0-9.]+) s after)");
  if (std::regex_search(log, m, re)) return std::stod(m[1]);
  return std::nullopt;
}

// Starts server 0 (active), then server 1 (standby), agents, simulator; the client has
// discovered the active server.
bool start_with_standby(test::Fleet& f) {
  if (!f.start_server(0) || !f.server(0)->wait_for_line("active (epoch", 20s)) return false;
  if (!f.start_server(1) || !f.server(1)->wait_for_line("standby for", 20s)) return false;
  for (const auto& role : f.options().roles) {
    if (!f.start_agent(role)) return false;
  }
  return f.start_sim() && f.client().wait_for_server(30s);
}

// Sends the scenario's request and SIGKILLs the active server while the `nth` step runs (the
// status names a step in flight); then waits for the outcome.
client::Result<client::Outcome> run_and_kill_mid_step(
    test::Fleet& f, const Scenario& s, int nth, std::chrono::steady_clock::time_point* killed) {
  msg::PlanRequest r = f.request("kill-" + s.name, s.domain, s.problem);
  client::Timeouts t;
  t.answer = 60s;
  t.total = 240s;
  auto handle = f.client().request(r, {}, t);
  if (!handle) return std::unexpected(handle.error());
  auto mid = handle->wait_for_status(
      [&](const msg::ExecutionStatus& st) {
        return st.in_flight.command_id != 0 && static_cast<int>(st.executed.size()) >= nth - 1;
      },
      120s);
  if (!mid) return std::unexpected(client::Error{client::ErrorCode::kTimeout, "no step ran"});
  std::this_thread::sleep_for(100ms);  // the agent has the command: the step runs
  *killed = std::chrono::steady_clock::now();
  f.kill_server(SIGKILL, 0);
  return handle->result().get();
}

void expect_no_step_twice(const test::Fleet& f) {
  EXPECT_TRUE(f.repeated_across_runs().empty())
      << "steps executed twice: " << fmt::format("{}", fmt::join(f.repeated_across_runs(), "; "));
  EXPECT_TRUE(f.repeated_executions().empty());
}

// Each agent ran the commands of at most `runs` server runs, one run after the other, never going
// back to an earlier one (its log is in the order it ran the steps).
void expect_runs_in_turn(const test::Fleet& f, const Scenario& s, size_t runs) {
  for (const auto& role : s.roles) {
    std::vector<std::string> order;
    for (const auto& e : f.executions()) {
      if (e.agent == role && (order.empty() || order.back() != e.incarnation)) {
        order.push_back(e.incarnation);
      }
    }
    EXPECT_LE(order.size(), runs) << role << " went back to an earlier server run";
  }
}

// FORCE SENSING with a standby: the active server SIGKILLed while the third step runs; the
// request keeps the simulator's truth, no step runs twice, two server runs issued commands, and
// the standby logged its takeover: `took`, seconds after it saw the active server gone.
void kill_force_sensing_mid_step(const test::FleetOptions& o, double* took) {
  const auto s = force_sensing();
  test::Fleet f(o);
  ASSERT_TRUE(start_with_standby(f));
  std::chrono::steady_clock::time_point killed;
  auto outcome = run_and_kill_mid_step(f, s, 3, &killed);
  test::expect_truthful_force_sensing(outcome);
  expect_no_step_twice(f);
  // Both runs issued commands, one after the other.
  EXPECT_EQ(f.issuing_runs().size(), 2u);
  ASSERT_TRUE(f.server(1)->wait_for_line("took over", 1s));
  const auto seconds = takeover_seconds(f.server(1)->output());
  ASSERT_TRUE(seconds) << f.server(1)->output();
  *took = *seconds;
}

}  // namespace

TEST(Standby, TheActiveServerKilledMidStepOfForceSensingIsReplacedAndTheRequestSucceeds) {
  double took = 0;
  kill_force_sensing_mid_step(options(190, force_sensing()), &took);
  if (HasFatalFailure()) return;
  RecordProperty("takeover_after_loss_s", fmt::format("{:.3f}", took));
  EXPECT_LE(took, 2.0) << "takeover after the active server was seen gone";
}

TEST(Standby, TheActiveServerKilledMidStepOfMobileManipulationIsReplacedAndTheRequestSucceeds) {
  const auto s = mobile_manipulation();
  test::Fleet f(options(191, s));
  ASSERT_TRUE(start_with_standby(f));
  std::chrono::steady_clock::time_point killed;
  auto outcome = run_and_kill_mid_step(f, s, 4, &killed);
  ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
  expect_no_step_twice(f);
  EXPECT_EQ(f.issuing_runs().size(), 2u);
  const auto took = takeover_seconds(f.server(1)->output());
  ASSERT_TRUE(took) << f.server(1)->output();
  EXPECT_LE(*took, 2.0);
}

TEST(Standby, ASingleServerKilledMidStepResumesFromItsJournal) {
  for (const auto& s : {force_sensing(), mobile_manipulation()}) {
    SCOPED_TRACE(s.name);
    test::Fleet f(options(s.name == "force_sensing" ? 192 : 193, s, /*journal=*/true));
    ASSERT_TRUE(f.start_all());
    msg::PlanRequest r = f.request("journal-" + s.name, s.domain, s.problem);
    client::Timeouts t;
    t.answer = 60s;
    t.total = 240s;
    t.takeover = 30s;  // the same server comes back: give it time to restart
    auto handle = f.client().request(r, {}, t);
    ASSERT_TRUE(handle);
    ASSERT_TRUE(handle->wait_for_status(
        [](const msg::ExecutionStatus& st) {
          return st.in_flight.command_id != 0 && st.executed.size() >= 2;
        },
        120s));
    std::this_thread::sleep_for(100ms);
    f.kill_server(SIGKILL, 0);
    ASSERT_TRUE(f.start_server(0));
    auto outcome = handle->result().get();
    if (s.name == "force_sensing") {
      test::expect_truthful_force_sensing(outcome);
    } else {
      ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
    }
    expect_no_step_twice(f);
    EXPECT_NE(f.server(0)->output().find("interrupted ones resumed"), std::string::npos)
        << f.server(0)->output();
  }
}

TEST(Standby, TwoServersStartedTogetherNeverBothCommandAndTheStandbyWritesNothing) {
  const auto s = force_sensing();
  test::Fleet f(options(194, s));
  ASSERT_TRUE(f.start_server(0));
  ASSERT_TRUE(f.start_server(1));
  for (const auto& role : s.roles) ASSERT_TRUE(f.start_agent(role));
  ASSERT_TRUE(f.start_sim());
  ASSERT_TRUE(f.client().wait_for_server(30s));
  // Exactly one of them claimed.
  const bool first = f.server(0)->wait_for_line("active (epoch", 10s);
  const bool second = f.server(1)->wait_for_line("active (epoch", 1s);
  ASSERT_NE(first, second) << "server 0: " << f.server(0)->output()
                           << "\nserver 1: " << f.server(1)->output();
  auto standby = f.server(first ? 1 : 0);
  EXPECT_TRUE(standby->wait_for_line("standby", 1s));

  auto outcome = f.run(f.request("together", s.domain, s.problem), 120s);
  test::expect_truthful_force_sensing(outcome);
  EXPECT_EQ(f.issuing_runs().size(), 1u) << "commands from two server runs";
  expect_no_step_twice(f);

  // The standby has no writer on the command, plan and status topics at all: the writers
  // matched by a reader of each belong to one participant, the active server's.
  auto p = dds::Participant::create({.domain_id = 194});
  ASSERT_TRUE(p);
  auto commands = dds::Reader<msg::StepCommand>::create(*p);
  auto plans = dds::Reader<msg::Plan>::create(*p);
  auto statuses = dds::Reader<msg::ExecutionStatus>::create(*p);
  ASSERT_TRUE(commands && plans && statuses);
  std::this_thread::sleep_for(1500ms);  // discovery
  std::set<std::string> writers;
  for (dds_entity_t reader : {commands->handle(), plans->handle(), statuses->handle()}) {
    dds_instance_handle_t handles[16];
    const int32_t n = dds_get_matched_publications(reader, handles, 16);
    ASSERT_GE(n, 1);
    for (int32_t i = 0; i < n; ++i) {
      dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, handles[i]);
      ASSERT_NE(e, nullptr);
      writers.insert(fmt::format("{:02x}", fmt::join(e->participant_key.v, "")));
      dds_builtintopic_free_endpoint(e);
    }
  }
  EXPECT_EQ(writers.size(), 1u) << "writers of commands, plans and statuses in " << writers.size()
                                << " participants";
}

// Partitions with Cyclone's deaf/mute controls (kvp-server --test-partition, on SIGUSR1).
TEST(Standby, ADeafStandbyDoesNotTakeOverAndWritesNothing) {
  const auto s = force_sensing();
  test::Fleet f(options(195, s));
  ASSERT_TRUE(f.start_server(0) && f.server(0)->wait_for_line("active (epoch", 20s));
  ASSERT_TRUE(f.start_server(1, {"--test-partition", "4:deaf"}) &&
              f.server(1)->wait_for_line("standby for", 20s));
  for (const auto& role : s.roles) ASSERT_TRUE(f.start_agent(role));
  ASSERT_TRUE(f.start_sim() && f.client().wait_for_server(30s));
  client::Timeouts t;
  t.total = 120s;
  auto handle = f.client().request(f.request("deaf-standby", s.domain, s.problem), {}, t);
  ASSERT_TRUE(handle);
  ASSERT_TRUE(handle->wait_for_status(
      [](const msg::ExecutionStatus& st) { return st.in_flight.command_id != 0; }, 60s));
  f.server(1)->kill(SIGUSR1);  // the standby hears nothing for 4 s: everyone seems gone
  ASSERT_TRUE(f.server(1)->wait_for_line("test partition", 5s));
  // It saw the active server vanish, but heard no agent after that: it must not claim.
  EXPECT_TRUE(f.server(1)->wait_for_line("is gone", 5s)) << f.server(1)->output();
  auto outcome = handle->result().get();
  test::expect_truthful_force_sensing(outcome);
  std::this_thread::sleep_for(2s);  // the partition is over
  EXPECT_EQ(f.server(1)->output().find("active (epoch"), std::string::npos)
      << f.server(1)->output();
  EXPECT_EQ(f.issuing_runs().size(), 1u);
  expect_no_step_twice(f);
}

TEST(Standby, AMutedActiveServerIsReplacedAndStepsDownWhenHeardAgain) {
  const auto s = force_sensing();
  test::Fleet f(options(196, s));
  ASSERT_TRUE(f.start_server(0, {"--test-partition", "5:mute"}) &&
              f.server(0)->wait_for_line("active (epoch", 20s));
  ASSERT_TRUE(f.start_server(1) && f.server(1)->wait_for_line("standby for", 20s));
  for (const auto& role : s.roles) ASSERT_TRUE(f.start_agent(role));
  ASSERT_TRUE(f.start_sim() && f.client().wait_for_server(30s));
  client::Timeouts t;
  t.total = 180s;
  auto handle = f.client().request(f.request("muted-active", s.domain, s.problem), {}, t);
  ASSERT_TRUE(handle);
  ASSERT_TRUE(handle->wait_for_status(
      [](const msg::ExecutionStatus& st) {
        return st.in_flight.command_id != 0 && st.executed.size() >= 2;
      },
      60s));
  f.server(0)->kill(SIGUSR1);  // the active server's samples reach nobody for 5 s
  // The standby takes over; when the old active server is heard again it steps down.
  EXPECT_TRUE(f.server(1)->wait_for_line("took over", 10s)) << f.server(1)->output();
  EXPECT_TRUE(f.server(0)->wait_for_line("stepping down", 15s)) << f.server(0)->output();
  auto outcome = handle->result().get();
  test::expect_truthful_force_sensing(outcome);
  expect_no_step_twice(f);
  // The agents ran commands of one server run, then of the other: never back.
  const auto runs = f.issuing_runs();
  EXPECT_LE(runs.size(), 2u);
  expect_runs_in_turn(f, s, 2);
}

// Two standbys: the active server killed mid-step is replaced by exactly one of them (the other
// stays a standby and writes nothing); that one killed mid-step in turn is replaced by the last.
// Three server runs issued commands, one after the other, and no step ran twice.
TEST(Standby, TwoStandbysReplaceTwoKilledServersOneAtATime) {
  const auto s = mobile_manipulation();
  auto o = options(197, s);
  o.speed = 5;  // steps of about 0.5 s: both kills land mid-plan, well before its 31st step
  test::Fleet f(o);
  ASSERT_TRUE(f.start_server(0) && f.server(0)->wait_for_line("active (epoch", 20s));
  for (size_t i : {1, 2}) {
    ASSERT_TRUE(f.start_server(i) && f.server(i)->wait_for_line("standby for", 20s));
  }
  for (const auto& role : s.roles) ASSERT_TRUE(f.start_agent(role));
  ASSERT_TRUE(f.start_sim() && f.client().wait_for_server(30s));
  client::Timeouts t;
  t.answer = 60s;
  t.total = 300s;
  auto handle = f.client().request(f.request("two-standbys", s.domain, s.problem), {}, t);
  ASSERT_TRUE(handle);
  auto mid_step = [&](size_t executed) {
    return handle->wait_for_status(
        [&](const msg::ExecutionStatus& st) {
          return !msg::is_terminal(st.state) && st.in_flight.command_id != 0 &&
                 st.executed.size() >= executed;
        },
        120s);
  };
  ASSERT_TRUE(mid_step(3)) << describe(handle->result().get()) << "\nserver 0:\n"
                           << f.server(0)->output();
  std::this_thread::sleep_for(100ms);
  f.kill_server(SIGKILL, 0);
  // Exactly one standby takes over.
  size_t second = 0;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until && second == 0) {
    for (size_t i : {1, 2}) {
      if (f.server(i)->output().find("took over") != std::string::npos) second = i;
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_NE(second, 0u) << f.server(1)->output() << "\n" << f.server(2)->output();
  const size_t third = second == 1 ? 2 : 1;
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(f.server(third)->output().find("took over"), std::string::npos)
      << "both standbys took over:\n"
      << f.server(third)->output();
  // The new active server runs steps; kill it mid-step too.
  ASSERT_TRUE(mid_step(10)) << describe(handle->result().get()) << "\nserver " << second << ":\n"
                            << f.server(second)->output();
  std::this_thread::sleep_for(100ms);
  f.kill_server(SIGKILL, second);
  EXPECT_TRUE(f.server(third)->wait_for_line("took over", 20s)) << f.server(third)->output();
  auto outcome = handle->result().get();
  ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
  expect_no_step_twice(f);
  EXPECT_EQ(f.issuing_runs().size(), 3u)
      << fmt::format("{}", fmt::join(f.issuing_runs(), ", ")) << "\nthe last server:\n"
      << f.server(third)->output();
  expect_runs_in_turn(f, s, 3);
}

// 10 % of every process's DDS packets dropped (XmitLossiness): a standby still takes over from
// the active server killed mid-step, the request succeeds with the simulator's truth, and no
// step runs twice.
TEST(Standby, UnderTenPercentLossTheStandbyTakesOverWithoutRunningAStepTwice) {
  auto o = options(198, force_sensing());
  o.loss_permille = 100;
  double took = 0;
  kill_force_sensing_mid_step(o, &took);
  if (HasFatalFailure()) return;
  RecordProperty("takeover_after_loss_s_lossy", fmt::format("{:.3f}", took));
}
