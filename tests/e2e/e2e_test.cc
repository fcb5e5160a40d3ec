// End-to-end tests of the product: real kvp-server, kvp-sim and kvp-agent processes over
// loopback DDS, driven through the client library (and raw DDS writers for malformed input).
// Each test runs its own deployment on its own DDS domain id (100..119).

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "client/client.h"
#include "force_sensing_expect.h"
#include "idl/dds/typed.h"
#include "process.h"
#include "seen_statuses.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

const std::string kDeploy = KVP_DEPLOY_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A server, a simulator and the agents of one robot, on one DDS domain.
struct Deployment {
  uint32_t domain = 0;
  std::optional<test::ChildProcess> server, sim;
  std::map<std::string, test::ChildProcess> agents;
  std::unique_ptr<client::Client> client;

  std::string journal;  // the server's journal file, if any

  Deployment(uint32_t domain_id, const std::string& scenario, const std::string& robot,
             const std::vector<std::string>& roles, double speed, std::string journal_file = "")
      : domain(domain_id), journal(std::move(journal_file)) {
    const std::string d = std::to_string(domain);
    const std::string path = kDeploy + "/scenarios/" + scenario + ".yaml";
    start_server();
    if (auto p =
            test::ChildProcess::spawn({KVP_SIM_BIN, "--domain-id", d, "--scenario", path, "--speed",
                                       std::to_string(speed), "--log-level", "warn"})) {
      sim.emplace(std::move(*p));
    }
    for (const auto& role : roles) {
      agents.emplace(
          role, *test::ChildProcess::spawn({KVP_AGENT_BIN, "--domain-id", d, "--scenario", path,
                                            "--robot", robot, "--role", role, "--speed",
                                            std::to_string(speed), "--log-level", "warn"}));
    }
    auto c = client::Client::create({.domain_id = domain});
    if (c) client = std::move(*c);
  }

  void start_server() {
    std::vector<std::string> argv = {KVP_SERVER_BIN, "--config", kDeploy + "/server.yaml",
                                     "--domain-id", std::to_string(domain)};
    if (!journal.empty()) argv.insert(argv.end(), {"--journal", journal});
    server.reset();
    if (auto p = test::ChildProcess::spawn(argv)) server.emplace(std::move(*p));
  }

  bool ready() {
    return server && sim && client && server->wait_for_line("up", 20s) &&
           client->wait_for_server(20s);
  }

  msg::PlanRequest request(const std::string& id, const std::string& domain_name,
                           const std::string& problem_file, const std::string& robot) const {
    msg::PlanRequest r;
    r.request_id = id;
    r.client_id = "e2e";
    r.domain = domain_name;
    r.problem = read(kDeploy + "/domains/problems/" + problem_file);
    if (!robot.empty()) r.robot_ids = {robot};
    r.options.mode = msg::Mode::kPlanAndExecute;
    return r;
  }

  // Sends `r` (60 s in all) and returns its handle once one of its steps runs; nullopt if that
  // does not happen within 10 s. `seen`, if given, gets one line per status the client saw.
  std::optional<client::RequestHandle> start_until_a_step_runs(
      msg::PlanRequest r, std::shared_ptr<test::SeenStatuses> seen = nullptr) {
    auto running = std::make_shared<std::atomic<bool>>(false);
    client::Callbacks cb;
    cb.on_status = [running, seen](const msg::ExecutionStatus& s) {
      if (seen) seen->add(s);
      if (s.state == msg::RequestState::kExecuting && !s.active_steps.empty()) *running = true;
    };
    client::Timeouts t;
    t.answer = 20s;
    t.total = 60s;
    auto handle = client->request(std::move(r), cb, t);
    if (!handle) return std::nullopt;
    for (int i = 0; i < 400 && !*running; ++i) std::this_thread::sleep_for(25ms);
    if (!*running) return std::nullopt;
    return *handle;
  }

  client::Result<client::Outcome> run(msg::PlanRequest r, client::Callbacks cb = {},
                                      std::chrono::seconds total = 120s) {
    client::Timeouts t;
    t.answer = 20s;
    t.total = total;
    auto handle = client->request(std::move(r), std::move(cb), t);
    if (!handle) return std::unexpected(handle.error());
    return handle->result().get();
  }
};

std::string describe(const client::Result<client::Outcome>& o) {
  if (!o) return "error: " + o.error().message;
  return "state " + std::to_string(static_cast<int>(o->state)) + ": " + o->reason;
}

}  // namespace

TEST(EndToEnd, MobileManipulationSucceeds) {
  Deployment d(100, "mobile_manipulation", "robotino1", {"base", "arm"}, 200);
  ASSERT_TRUE(d.ready());
  auto outcome = d.run(d.request("mm", "mobile_manipulation", "stacking-03.kvp", "robotino1"));
  ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
  ASSERT_TRUE(outcome->plan);
  int pickups = 0;
  for (const auto& n : outcome->plan->nodes) pickups += n.action == "pickUp";
  EXPECT_EQ(pickups, 5);
  EXPECT_FLOAT_EQ(outcome->status.progress, 1.0f);
  // deploy/server.yaml plans this domain with geometry: each base move carries the swept-checked
  // arm motion and the base pose the oracle found, 0.5 m before the location (s_b1 at x 1.0).
  for (const auto& n : outcome->plan->nodes) {
    if (n.action != "moveCloseTo") continue;
    EXPECT_EQ(n.motion.joints.joint_names.size(), 5u) << n.arguments[0];
    EXPECT_GE(n.motion.joints.points.size(), 2u) << n.arguments[0];
    ASSERT_FALSE(n.motion.base.empty()) << n.arguments[0];
    if (n.arguments[0] == "s_b1") {
      EXPECT_NEAR(n.motion.base.back().pose.x, 0.5, 1e-6);
      EXPECT_NEAR(n.motion.base.back().pose.y, 1.0, 1e-6);
    }
  }
}

TEST(EndToEnd, ForceSensingTakesTheBranchesTheTruthSelects) {
  Deployment d(101, "force_sensing", "lwr1", {"arm", "force"}, 200);
  ASSERT_TRUE(d.ready());
  test::expect_truthful_force_sensing(
      d.run(d.request("fs", "force_sensing", "force-03.kvp", "lwr1")));
}

TEST(EndToEnd, InjectedStepFailureIsReplannedIntoASuccessfulRevision) {
  Deployment d(102, "mobile_manipulation_faulty", "robotino1", {"base", "arm"}, 200);
  ASSERT_TRUE(d.ready());
  std::vector<uint32_t> revisions;
  client::Callbacks cb;
  cb.on_plan = [&](const msg::Plan& p) { revisions.push_back(p.revision); };
  auto outcome =
      d.run(d.request("faulty", "mobile_manipulation", "stacking-03.kvp", "robotino1"), cb);
  ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
  EXPECT_GE(outcome->status.revision, 2u);
  ASSERT_TRUE(outcome->plan);
  EXPECT_EQ(outcome->plan->revision, outcome->status.revision);
}

TEST(EndToEnd, AWorldChangeThatContradictsThePlanIsReplanned) {
  // deploy/scenarios/force_sensing_displaced.yaml: during the first grasp, c2 is moved to the
  // target by someone else.
  Deployment d(106, "force_sensing_displaced", "lwr1", {"arm", "force"}, 200);
  ASSERT_TRUE(d.ready());
  std::vector<msg::Plan> plans;
  client::Callbacks cb;
  cb.on_plan = [&](const msg::Plan& p) { plans.push_back(p); };
  auto outcome = d.run(d.request("moved", "force_sensing", "force-03.kvp", "lwr1"), cb);
  ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
  ASSERT_TRUE(outcome->plan);
  EXPECT_EQ(outcome->plan->revision, 2u);
  // The first plan moves c2; the replanned one leaves it where the world shows it.
  auto touches_c2 = [](const msg::Plan& p) {
    for (const auto& n : p.nodes) {
      for (const auto& a : n.arguments) {
        if (a == "c2") return true;
      }
    }
    return false;
  };
  ASSERT_FALSE(plans.empty());
  // (Revision 1 may be superseded before the client takes it: the plan topic keeps the latest.)
  if (plans.front().revision == 1) {
    EXPECT_TRUE(touches_c2(plans.front()));
  }
  EXPECT_FALSE(touches_c2(*outcome->plan));
}

TEST(EndToEnd, CancelMidExecutionEndsCanceledWithTheAgentsStopped) {
  Deployment d(103, "mobile_manipulation", "robotino1", {"base", "arm"}, 1);
  ASSERT_TRUE(d.ready());
  auto handle = d.start_until_a_step_runs(
      d.request("cancel-me", "mobile_manipulation", "stacking-03.kvp", "robotino1"));
  ASSERT_TRUE(handle);
  std::this_thread::sleep_for(300ms);  // the first motion (4 s at speed 1) is under way
  const auto asked = std::chrono::steady_clock::now();
  ASSERT_TRUE(d.client->cancel("cancel-me", "test"));
  auto outcome = handle->result().get();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kCanceled) << outcome->reason;
  EXPECT_LT(seconds, 5.0);
  // The agents are idle (stopped), not finishing the motion.
  auto participant = dds::Participant::create({.domain_id = d.domain}).value();
  auto status = dds::Reader<msg::AgentStatus>::create(participant).value();
  std::map<msg::Role, msg::AgentState> agents;
  for (int i = 0; i < 40 && agents.size() < 2; ++i) {
    auto samples = status.take().value();
    for (auto& s : samples) {
      if (s.info.valid_data) agents[s.data.role] = s.data.state;
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(agents.size(), 2u);
  for (auto [role, state] : agents) EXPECT_EQ(state, msg::AgentState::kIdle);
}

TEST(EndToEnd, AgentKilledMidStepIsDetectedAndTheRequestFails) {
  Deployment d(104, "mobile_manipulation", "robotino1", {"base", "arm"}, 1);
  ASSERT_TRUE(d.ready());
  auto handle = d.start_until_a_step_runs(
      d.request("kill", "mobile_manipulation", "stacking-03.kvp", "robotino1"));
  ASSERT_TRUE(handle);  // the first step, moveCloseTo, runs on the base agent
  d.agents.at("base").kill(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  auto outcome = handle->result().get();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kFailed);
  EXPECT_NE(outcome->reason.find("lost"), std::string::npos) << outcome->reason;
  // Liveliness lease 1 s (idl/README.md); the stated bound is 3 s.
  EXPECT_LT(seconds, 3.0);
  RecordProperty("agent_loss_detected_after_s", std::to_string(seconds));
}

TEST(EndToEnd, BadRequestsAreAnsweredAndTheServerKeepsServing) {
  Deployment d(105, "force_sensing", "lwr1", {"arm", "force"}, 200);
  ASSERT_TRUE(d.ready());
  auto expect_failed = [&](msg::PlanRequest r, const std::string& expected) {
    r.options.mode = msg::Mode::kPlanOnly;
    auto outcome = d.run(r, {}, 30s);
    ASSERT_TRUE(outcome) << r.request_id << ": " << outcome.error().message;
    EXPECT_EQ(outcome->state, msg::RequestState::kFailed) << r.request_id;
    EXPECT_NE(outcome->reason.find(expected), std::string::npos)
        << r.request_id << ": " << outcome->reason;
  };
  auto good = d.request("good", "force_sensing", "force-02.kvp", "lwr1");

  auto unknown_domain = good;
  unknown_domain.request_id = "unknown-domain";
  unknown_domain.domain = "juggling";
  expect_failed(unknown_domain, "unknown domain 'juggling'");

  auto syntax = good;
  syntax.request_id = "syntax";
  syntax.problem = "problem p for force_sensing\ninit:\n  K(handEmpty\n";
  expect_failed(syntax, "request:syntax:4:1: error: expected ')'");

  auto unknown_object = good;
  unknown_object.request_id = "unknown-object";
  unknown_object.problem.replace(unknown_object.problem.find("K(on(c1, target))"), 17,
                                 "K(on(c7, target))");
  expect_failed(unknown_object, "c7");

  auto unknown_robot = good;
  unknown_robot.request_id = "unknown-robot";
  unknown_robot.robot_ids = {"r2d2"};
  unknown_robot.options.mode = msg::Mode::kPlanAndExecute;
  {
    auto outcome = d.run(unknown_robot, {}, 30s);
    ASSERT_TRUE(outcome);
    EXPECT_EQ(outcome->state, msg::RequestState::kFailed);
    EXPECT_NE(outcome->reason.find("r2d2"), std::string::npos) << outcome->reason;
  }

  // Malformed samples bypass the client's own validation: raw writers, unchecked.
  auto participant = dds::Participant::create({.domain_id = d.domain}).value();
  auto world = dds::Writer<msg::WorldState>::create(participant).value();
  auto requests = dds::Writer<msg::PlanRequest>::create(participant).value();
  auto statuses = dds::Reader<msg::ExecutionStatus>::create(participant).value();
  ASSERT_TRUE(world.wait_for_readers(1, 10s));
  msg::WorldState nan_world;
  nan_world.source_id = "simulator";
  nan_world.objects.push_back({"c1", "container", {}, "cylinder 0.04 0.12", {}});
  nan_world.objects[0].pose.position.x = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(world.write_unchecked(nan_world));

  auto oversized = good;
  oversized.request_id = "oversized";
  oversized.problem.append(msg::kMaxTextBytes, '#');
  ASSERT_TRUE(requests.write_unchecked(oversized));
  bool answered = false;
  for (int i = 0; i < 200 && !answered; ++i) {
    auto samples = statuses.take().value();
    for (auto& s : samples) {
      if (s.info.valid_data && s.data.request_id == "oversized" &&
          s.data.state == msg::RequestState::kFailed) {
        answered = true;
        EXPECT_NE(s.data.reason.find("larger than"), std::string::npos) << s.data.reason;
      }
    }
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(answered) << "no FAILED status for the oversized request";

  // After all that, a good request still plans and executes.
  auto outcome = d.run(good);
  ASSERT_TRUE(outcome && outcome->succeeded()) << describe(outcome);
  EXPECT_TRUE(d.server->wait(0ms) == std::nullopt) << "the server exited";
}

TEST(EndToEnd, AServerKilledMidStepComesBackFromItsJournalAndFinishesTheRequest) {
  const std::string journal = (std::filesystem::temp_directory_path() /
                               ("kvp-e2e-journal-" + std::to_string(::getpid()) + ".jsonl"))
                                  .string();
  std::filesystem::remove(journal);
  Deployment d(107, "force_sensing", "lwr1", {"arm", "force"}, 20, journal);
  ASSERT_TRUE(d.ready());
  auto seen = std::make_shared<test::SeenStatuses>();
  auto handle = d.start_until_a_step_runs(
      d.request("cut-short", "force_sensing", "force-03.kvp", "lwr1"), seen);
  ASSERT_TRUE(handle);
  d.server->kill(SIGKILL);  // no shutdown: the journal shows the request as running
  const auto first_epoch = test::claimed_epoch(d.server->output());

  // The restarted server resumes it from the journal (the step in flight is asked about, not
  // run again) and the client, still waiting, sees it succeed.
  d.start_server();
  ASSERT_TRUE(d.server && d.server->wait_for_line("up", 20s));
  // Its writers must be stronger than the dead run's, which the agents and the client keep
  // until that run's participant lease ends (10 s): with equal strength DDS hands each
  // instance to the writer of the lower GUID, and half the restarts were not heard for 10 s
  // (and a request that ended within them was never seen to end).
  ASSERT_TRUE(d.server->wait_for_line("active (epoch", 20s)) << d.server->output();
  const auto second_epoch = test::claimed_epoch(d.server->output());
  ASSERT_TRUE(first_epoch && second_epoch) << d.server->output();
  EXPECT_GT(*second_epoch, *first_epoch);
  auto outcome = handle->result().get();
  test::expect_truthful_force_sensing(outcome);
  if (!outcome) {
    ADD_FAILURE() << "where it stood: the statuses the client saw:\n"
                  << seen->text() << "the restarted server's log:\n"
                  << d.server->output();
  }
  EXPECT_TRUE(d.server->wait_for_line("interrupted ones resumed", 1s)) << d.server->output();

  // The restarted server serves requests again. (Not an execution from force-02's initial
  // state: the aborted run may have left a container in the hand, which world_facts do not
  // turn into knowledge.)
  auto r = d.request("after-restart", "force_sensing", "force-02.kvp", "lwr1");
  r.options.mode = msg::Mode::kPlanOnly;
  auto again = d.run(r);
  ASSERT_TRUE(again && again->succeeded()) << describe(again);
  std::filesystem::remove(journal);
}
