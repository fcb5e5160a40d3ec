// Exactly once, on real processes (issue 12): a robot never does a step twice, never reports a
// step it did not do, and a client never receives another request's result. Each test is a
// regression test of a failure seen on the build before it: its comment says which.
// DDS domains 140-159.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "fleet.h"
#include "idl/msg/time.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

test::FleetOptions force_fleet(uint32_t domain, double speed = 200) {
  return {.domain = domain,
          .scenario = "force_sensing",
          .robot = "lwr1",
          .roles = {"arm", "force"},
          .speed = speed};
}

std::string describe(const client::Result<client::Outcome>& o) {
  if (!o) return "error: " + o.error().message;
  return fmt::format("{}: {}", static_cast<int>(o->state), o->reason);
}

const msg::ObjectState* object(const msg::WorldState& w, const std::string& id) {
  for (const auto& o : w.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

std::string attribute(const msg::ObjectState& o, const std::string& key) {
  for (const auto& kv : o.attributes) {
    if (kv.key == key) return kv.value;
  }
  return "";
}

// Every container of the force scenario is on the target table (y 0.4) and in no hand.
bool all_on_target(const msg::WorldState& truth) {
  for (const char* c : {"c1", "c2", "c3"}) {
    const auto* o = object(truth, c);
    if (!o || std::abs(o->pose.position.y - 0.4) > 0.15 || !attribute(*o, "held_by").empty()) {
      return false;
    }
  }
  return true;
}

// The transfer each container got matches the simulator's truth: upright iff spillable.
void expect_transfers_match_truth(const std::vector<test::Execution>& runs,
                                  const msg::WorldState& truth, const std::string& request) {
  for (const auto& e : runs) {
    if (e.request_id != request || !e.action.starts_with("transfer")) continue;
    const auto* o = object(truth, e.arguments.at(0));
    ASSERT_TRUE(o);
    EXPECT_EQ(e.action == "transferUpright", attribute(*o, "spillable") == "true")
        << e.action << " " << e.arguments.at(0);
  }
}

}  // namespace

// Item 1: a server restarted without its journal (agents still running) sent `lift` for a
// request id used before, and the agent answered at once from its old entry: "SUCCEEDED" in
// 0.08 s with no step run and a sensing outcome against the truth. Also: the restarted
// simulator merged the agents' last reports of its predecessor's world.
TEST(ExactlyOnce, ANewServerRunIsNeverAnsweredFromAnOldRunsEntries) {
  test::Fleet fleet(force_fleet(140));
  ASSERT_TRUE(fleet.start_all());
  auto first = fleet.run(fleet.request("again", "force_sensing", "force-03.kvp"), 60s);
  ASSERT_TRUE(first && first->succeeded()) << describe(first);
  const auto before = fleet.executions();
  ASSERT_GE(before.size(), 12u);  // 3 x (grasp, lift, transfer, putDown)

  fleet.kill_server(SIGKILL);
  fleet.kill_sim(SIGTERM);
  ASSERT_TRUE(fleet.start_sim());  // a fresh world: the containers on `source` again
  ASSERT_TRUE(fleet.start_server());
  ASSERT_TRUE(fleet.client().wait_for_server(30s));
  auto truth = fleet.truth(2s);
  ASSERT_TRUE(truth);
  ASSERT_FALSE(all_on_target(*truth)) << "the restarted simulator kept its predecessor's world";

  auto second = fleet.run(fleet.request("again", "force_sensing", "force-03.kvp"), 60s);
  ASSERT_TRUE(second && second->succeeded()) << describe(second);
  const auto after = fleet.executions();
  ASSERT_GE(after.size(), before.size() + 12) << "the second run's steps were not executed";
  std::set<std::string> first_runs;
  for (const auto& e : before) first_runs.insert(e.incarnation);
  size_t by_the_new_run = 0;
  for (const auto& e : after) by_the_new_run += !first_runs.contains(e.incarnation);
  EXPECT_EQ(by_the_new_run, after.size() - before.size());  // all of them by the new server run
  truth = fleet.truth(2s);
  ASSERT_TRUE(truth);
  EXPECT_TRUE(all_on_target(*truth));
  expect_transfers_match_truth(after, *truth, "again");
  EXPECT_TRUE(fleet.repeated_executions().empty());
}

// Item 2: a second request under an id already used, whatever its content, was never run and
// its client received the first request's plan and SUCCEEDED as its own.
TEST(ExactlyOnce, AReusedRequestIdIsRefusedNeverAnsweredWithTheOldOutcome) {
  test::Fleet fleet(force_fleet(141));
  ASSERT_TRUE(fleet.start_server());
  ASSERT_TRUE(fleet.client().wait_for_server(30s));
  auto plan_only = fleet.request("reused", "force_sensing", "force-03.kvp");
  plan_only.options.mode = msg::Mode::kPlanOnly;
  auto first = fleet.run(plan_only, 30s);
  ASSERT_TRUE(first && first->succeeded()) << describe(first);

  auto other = plan_only;
  other.problem =
      "problem p for force_sensing\nobjects:\n  c1 : container\n"
      "  source target : table\ninit:\n  K(handEmpty)\n  K(on(c1, target))\n"
      "goal:\n  K(on(c1, source)) & K(handEmpty)\n";
  auto second = fleet.run(other, 30s);
  ASSERT_TRUE(second) << describe(second);
  EXPECT_EQ(second->state, msg::RequestState::kFailed);
  EXPECT_NE(second->reason.find("already used"), std::string::npos) << second->reason;

  // The same id from another client is another request, and is served.
  auto c = client::Client::create({.domain_id = 141, .client_id = "someone-else"});
  ASSERT_TRUE(c);
  client::Timeouts t;
  t.answer = 30s;
  t.total = 30s;
  auto handle = (*c)->request(other, {}, t);
  ASSERT_TRUE(handle);
  const auto& third = handle->result().get();
  ASSERT_TRUE(third && third->succeeded()) << describe(third);
}

// Item 4: only the agent that ran a step waited for the simulator's truth to show its effect;
// the force agent's lift(c2) failed "not in the hand" 1 ms after the arm's grasp(c2).
TEST(ExactlyOnce, AStepWaitsUntilItsAgentSeesTheEffectsItDependsOn) {
  test::Fleet fleet(force_fleet(142));
  ASSERT_TRUE(fleet.start_agent("force"));
  ASSERT_TRUE(fleet.start_sim());
  auto p = dds::Participant::create({.domain_id = 142});
  ASSERT_TRUE(p);
  auto commands = dds::Writer<msg::StepCommand>::create(*p);
  auto results = dds::Reader<msg::StepResult>::create(*p);
  auto reports = dds::Writer<msg::WorldState>::create(*p);
  ASSERT_TRUE(commands && results && reports);
  ASSERT_TRUE(commands->wait_for_readers(1, 10s));

  // The grasp's report, not written yet: the lift depends on it.
  const uint64_t grasp_report = static_cast<uint64_t>(msg::to_seconds(msg::now()) * 1e9);
  msg::StepCommand lift;
  lift.robot_id = "lwr1";
  lift.role = msg::Role::kForceSensor;
  lift.incarnation = 99;
  lift.command_id = 1;
  lift.request_id = "causal";
  lift.step_id = 2;
  lift.action = "lift";
  lift.arguments = {"c2", "source"};
  lift.depends_on = {{"agent/lwr1/arm", grasp_report}};
  lift.stamp = msg::now();
  ASSERT_TRUE(commands->write(lift));
  std::this_thread::sleep_for(300ms);  // the agent waits rather than failing on its stale view

  msg::WorldState grasped;
  grasped.source_id = "agent/lwr1/arm";
  grasped.sequence_number = grasp_report;
  grasped.stamp = msg::now();
  auto truth = fleet.truth(5s);
  ASSERT_TRUE(truth);
  msg::ObjectState c2 = *object(*truth, "c2");
  c2.attributes = {{"held_by", "lwr1"}};
  grasped.objects = {c2};
  ASSERT_TRUE(reports->write(grasped));

  std::optional<msg::StepResult> ended;
  for (int i = 0; i < 200 && !ended; ++i) {
    if (auto got = results->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data && s.data.command_id == 1 && s.data.incarnation == 99 &&
            (s.data.state == msg::StepState::kSucceeded ||
             s.data.state == msg::StepState::kFailed ||
             s.data.state == msg::StepState::kRejected)) {
          ended = s.data;
        }
      }
    }
    std::this_thread::sleep_for(25ms);
  }
  ASSERT_TRUE(ended);
  EXPECT_EQ(ended->state, msg::StepState::kSucceeded) << ended->reason;
  EXPECT_EQ(ended->outcome.kind, msg::OutcomeKind::kBool);
  EXPECT_FALSE(ended->outcome.flag);  // c2 is not spillable in the scenario's truth
}

// Item 6: after an abort the hand still held a container; world facts left held objects out,
// so four revisions in 3 s each began with the same impossible grasp.
TEST(ExactlyOnce, AContainerLeftInTheHandIsPlannedFrom) {
  test::Fleet fleet(force_fleet(143, 4));  // slow enough to cancel during lift
  ASSERT_TRUE(fleet.start_all());
  std::atomic<bool> lifting{false};
  client::Callbacks cb;
  client::RequestHandle* current = nullptr;
  cb.on_status = [&](const msg::ExecutionStatus& s) {
    if (s.active_steps.empty() || current == nullptr) return;
    auto plan = current->latest_plan();
    if (!plan) return;
    for (const auto& n : plan->nodes) {
      if (n.step_id == s.active_steps.front() && n.action == "lift") lifting = true;
    }
  };
  client::Timeouts t;
  t.answer = 30s;
  t.total = 60s;
  auto handle =
      fleet.client().request(fleet.request("abort", "force_sensing", "force-03.kvp"), cb, t);
  ASSERT_TRUE(handle);
  current = &*handle;
  for (int i = 0; i < 400 && !lifting; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(lifting);
  ASSERT_TRUE(fleet.client().cancel("abort", "leave it in the hand"));
  const auto& canceled = handle->result().get();
  ASSERT_TRUE(canceled) << describe(canceled);
  ASSERT_EQ(canceled->state, msg::RequestState::kCanceled) << canceled->reason;
  std::this_thread::sleep_for(300ms);
  auto truth = fleet.truth(2s);
  ASSERT_TRUE(truth);
  std::string held;
  for (const auto& o : truth->objects) {
    if (attribute(o, "held_by") == "lwr1") held = o.id;
  }
  ASSERT_FALSE(held.empty()) << "the canceled lift left nothing in the hand";

  auto next = fleet.run(fleet.request("after-abort", "force_sensing", "force-03.kvp"), 60s);
  ASSERT_TRUE(next && next->succeeded()) << describe(next);
  ASSERT_TRUE(next->plan);
  ASSERT_FALSE(next->plan->nodes.empty());
  EXPECT_EQ(next->plan->nodes.front().action, "lift");
  EXPECT_EQ(next->plan->nodes.front().arguments.at(0), held);
  EXPECT_EQ(next->status.revision, 1u) << "replanned: " << next->reason;
  truth = fleet.truth(2s);
  ASSERT_TRUE(truth);
  EXPECT_TRUE(all_on_target(*truth));
}

// Item 7: Ctrl-C on `kvp execute` ended the client and left the robot running the plan.
TEST(ExactlyOnce, CtrlCOnKvpExecuteCancelsTheRequest) {
  test::Fleet fleet(force_fleet(144, 2));
  ASSERT_TRUE(fleet.start_all());
  auto cli = test::ChildProcess::spawn(
      {KVP_CLI_BIN, "--domain-id", "144", "--timeout", "30", "execute", "-d", "force_sensing", "-p",
       std::string(KVP_DEPLOY_DIR) + "/domains/problems/force-03.kvp", "-r", "lwr1", "--request-id",
       "ctrl-c"});
  ASSERT_TRUE(cli);
  ASSERT_TRUE(cli->wait_for_line("executing", 30s)) << cli->output();
  std::this_thread::sleep_for(500ms);
  cli->kill(SIGINT);
  const auto rc = cli->wait(20s);
  ASSERT_TRUE(rc) << cli->output();
  EXPECT_NE(cli->output().find("canceling request ctrl-c"), std::string::npos) << cli->output();
  EXPECT_NE(cli->output().find("canceled"), std::string::npos) << cli->output();
  // The request ended CANCELED on the server, and no step started after the cancel.
  auto follower = fleet.client().follow("ctrl-c");
  ASSERT_TRUE(follower);
  const auto& outcome = follower->result().get();
  ASSERT_TRUE(outcome) << describe(outcome);
  EXPECT_EQ(outcome->state, msg::RequestState::kCanceled);
  EXPECT_NE(outcome->reason.find("Ctrl-C"), std::string::npos) << outcome->reason;
  const auto steps = fleet.executions().size();
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(fleet.executions().size(), steps);
}

// Item 8: a StepCommand with 200000 arguments was accepted and executed; a 1 MB token in a
// problem was copied whole into the failure reason, the plan, the status and the log.
TEST(ExactlyOnce, OversizedWireFieldsAreRefusedWithABoundedReason) {
  test::Fleet fleet(force_fleet(145));
  ASSERT_TRUE(fleet.start_all());
  auto p = dds::Participant::create({.domain_id = 145});
  ASSERT_TRUE(p);
  auto commands = dds::Writer<msg::StepCommand>::create(*p);
  ASSERT_TRUE(commands);
  ASSERT_TRUE(commands->wait_for_readers(1, 10s));
  msg::StepCommand huge;
  huge.robot_id = "lwr1";
  huge.role = msg::Role::kArm;
  huge.incarnation = 5;
  huge.command_id = 1;
  huge.request_id = "huge";
  huge.action = "grasp";
  huge.arguments.assign(200000, "c1");
  huge.stamp = msg::now();
  EXPECT_FALSE(commands->write(huge));           // refused before it leaves...
  ASSERT_TRUE(commands->write_unchecked(huge));  // ...and on receipt when sent anyway
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(fleet.executions().empty()) << "an oversized command was executed";

  auto bad = fleet.request("token", "force_sensing", "force-03.kvp");
  bad.options.mode = msg::Mode::kPlanOnly;
  bad.problem =
      "problem p for force_sensing\nobjects:\n  " + std::string(1000000, 'x') + " : container\n";
  auto outcome = fleet.run(bad, 30s);
  ASSERT_TRUE(outcome) << describe(outcome);
  EXPECT_EQ(outcome->state, msg::RequestState::kFailed);
  EXPECT_LE(outcome->reason.size(), msg::kMaxReasonBytes);
  ASSERT_TRUE(outcome->plan);
  EXPECT_LE(outcome->plan->reason.size(), msg::kMaxReasonBytes);
  EXPECT_LT(fleet.server()->output().size(), 100000u);
}
