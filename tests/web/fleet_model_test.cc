// FleetModel: bounds, change log, agents, servers, the request detail. No DDS.
#include "client/web/fleet_model.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <thread>

#include "plan_gen.h"

using namespace kvp;
using client::web::FleetModel;
using client::web::ModelLimits;
using namespace std::chrono_literals;

TEST(FleetModel, RequestsStayBoundedAndLiveOnesOutliveFinishedOnes) {
  std::mt19937 rng(18);
  ModelLimits limits;
  limits.max_requests = 50;
  limits.max_requests_with_plans = 5;
  FleetModel model(limits);
  std::set<std::string> live;
  for (int i = 0; i < 2000; ++i) {
    const std::string id = "q/" + std::to_string(i);
    // At most 20 live at once, far fewer than the bound.
    auto s = live.size() < 20 && rng() % 4 == 0 ? msg::RequestState::kExecuting
                                                : msg::RequestState::kSucceeded;
    if (s == msg::RequestState::kExecuting) live.insert(id);
    model.on_status(test::web::status_of(id, static_cast<uint32_t>(i % 64), s, i));
    if (rng() % 3 == 0) model.on_plan(test::web::random_plan(rng, id, 1, 30));
    ASSERT_LE(model.request_count(), 50u);
    ASSERT_LE(model.plan_count(), 5u * limits.max_revisions);
  }
  const auto list = model.requests_json();
  std::set<std::string> held;
  for (const auto& r : list) held.insert(r["id"].get<std::string>());
  for (const auto& id : live) EXPECT_TRUE(held.contains(id)) << id << " live but forgotten";
  // Newest stamp first.
  for (size_t i = 1; i < list.size(); ++i) {
    EXPECT_GE(list[i - 1]["stamp"].get<double>(), list[i]["stamp"].get<double>());
  }
}

TEST(FleetModel, RevisionsPerRequestAreBoundedAndMotionsStripped) {
  std::mt19937 rng(7);
  ModelLimits limits;
  limits.max_revisions = 4;
  FleetModel model(limits);
  for (uint32_t rev = 1; rev <= 10; ++rev) {
    auto p = test::web::random_plan(rng, "a", rev, 20);
    p.nodes[0].motion.joints.joint_names = {"j1"};
    model.on_plan(p);
  }
  EXPECT_FALSE(model.plan("a", 6));
  ASSERT_TRUE(model.plan("a", 7));
  EXPECT_TRUE(model.plan("a", 7)->nodes[0].motion.joints.joint_names.empty());
  auto d = model.request_json("a");
  ASSERT_TRUE(d);
  EXPECT_EQ((*d)["revisions"].size(), 4u);
  EXPECT_EQ((*d)["revisions"][0]["revision"], 7);
}

TEST(FleetModel, PlanJsonNamesEdgesByStepId) {
  std::mt19937 rng(3);
  FleetModel model;
  const auto p = test::web::random_plan(rng, "a", 2, 200);
  model.on_plan(p);
  auto j = model.plan_json("a", 2);
  ASSERT_TRUE(j);
  ASSERT_EQ((*j)["nodes"].size(), p.nodes.size());
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    const auto& n = (*j)["nodes"][i];
    EXPECT_EQ(n["step_id"], p.nodes[i].step_id);
    ASSERT_EQ(n["edges"].size(), p.nodes[i].edges.size());
    for (size_t e = 0; e < p.nodes[i].edges.size(); ++e) {
      EXPECT_EQ(n["edges"][e]["to"], p.nodes[p.nodes[i].edges[e].child].step_id);
    }
    const std::string kind = n["kind"];
    if (p.nodes[i].kind == msg::NodeKind::kBranch) {
      EXPECT_EQ(kind, "branch");
    }
    if (p.nodes[i].kind == msg::NodeKind::kGoal) {
      EXPECT_EQ(kind, "goal");
    }
  }
  EXPECT_FALSE(model.plan_json("a", 3));
  EXPECT_FALSE(model.plan_json("b", 2));
}

TEST(FleetModel, WaitChangesReportsWhatChangedAndResetsPastTheLog) {
  ModelLimits limits;
  limits.max_changes = 8;
  FleetModel model(limits);
  const auto v0 = model.version();
  std::thread writer([&] {
    std::this_thread::sleep_for(50ms);
    model.on_status(test::web::status_of("x", 1, msg::RequestState::kExecuting, 1));
  });
  auto c = model.wait_changes(v0, 30s);
  writer.join();
  ASSERT_FALSE(c.reset);
  ASSERT_EQ(c.changes.size(), 1u);
  EXPECT_EQ(c.changes[0].kind, "request");
  EXPECT_EQ(c.changes[0].id, "x");
  const auto v1 = c.version;
  for (int i = 0; i < 20; ++i) {
    model.on_status(test::web::status_of("x", 1, msg::RequestState::kExecuting, 2 + i));
  }
  EXPECT_TRUE(model.wait_changes(v1, 0ms).reset);
  // Nothing new: returns after the time-out with no change.
  auto none = model.wait_changes(model.version(), 20ms);
  EXPECT_FALSE(none.reset);
  EXPECT_TRUE(none.changes.empty());
}

TEST(FleetModel, HeartbeatsOnlyChangeTheFleetWhenTheirContentChanges) {
  FleetModel model;
  msg::AgentStatus a;
  a.robot_id = "lwr1";
  a.role = msg::Role::kArm;
  a.agent_incarnation = 5;
  model.on_agent(a, true);
  const auto v = model.version();
  for (int i = 1; i < 10; ++i) {
    a.stamp = {i, 0};
    model.on_agent(a, true);
  }
  EXPECT_EQ(model.version(), v);
  a.state = msg::AgentState::kBusy;
  model.on_agent(a, true);
  EXPECT_GT(model.version(), v);
  auto f = model.fleet_json();
  ASSERT_EQ(f["agents"].size(), 1u);
  EXPECT_EQ(f["agents"][0]["state"], "busy");
  EXPECT_TRUE(f["agents"][0]["alive"].get<bool>());
  model.on_agent(a, false);
  EXPECT_FALSE(model.fleet_json()["agents"][0]["alive"].get<bool>());
}

TEST(FleetModel, AnAgentsCommandIsNamedByTheRequestWhoseInFlightItIs) {
  FleetModel model;
  auto s = test::web::status_of("job", 3, msg::RequestState::kExecuting, 1);
  s.revision = 2;
  s.in_flight.incarnation = 77;
  s.in_flight.command_id = 9;
  s.in_flight.step_id = 14;
  s.in_flight.action = "lift";
  s.robot_id = "lwr1";
  model.on_status(s);
  auto q = test::web::status_of("next", 4, msg::RequestState::kAccepted, 2);
  q.robot_id = "lwr1";
  q.queue_position = 1;
  model.on_status(q);
  msg::AgentStatus a;
  a.robot_id = "lwr1";
  a.role = msg::Role::kForceSensor;
  a.state = msg::AgentState::kBusy;
  a.current_incarnation = 77;
  a.current_command_id = 9;
  model.on_agent(a, true);
  auto f = model.fleet_json();
  EXPECT_EQ(f["agents"][0]["request_id"], "job");
  EXPECT_EQ(f["agents"][0]["step"], "r2:14");
  ASSERT_EQ(f["robots"].size(), 1u);
  ASSERT_EQ(f["robots"][0]["queue"].size(), 2u);
  EXPECT_EQ(f["robots"][0]["queue"][0]["request_id"], "job");
  EXPECT_EQ(f["robots"][0]["queue"][1]["request_id"], "next");
  // Another server run's command with the same id is not this request's.
  a.current_incarnation = 78;
  model.on_agent(a, true);
  EXPECT_TRUE(model.fleet_json()["agents"][0]["request_id"].is_null());
}

TEST(FleetModel, TheActiveServerIsTheLiveActiveOneOfTheHighestEpoch) {
  FleetModel model;
  msg::ServerPresence a{.incarnation = 1, .state = msg::ServerState::kActive, .epoch = 1};
  msg::ServerPresence b{.incarnation = 2, .state = msg::ServerState::kStandby, .epoch = 0};
  model.on_server(a, true);
  model.on_server(b, true);
  EXPECT_EQ(model.fleet_json()["active_server"], "0000000000000001");
  // Takeover: a is cut off (still alive, still says ACTIVE), b claims epoch 2.
  b.state = msg::ServerState::kActive;
  b.epoch = 2;
  model.on_server(b, true);
  EXPECT_EQ(model.fleet_json()["active_server"], "0000000000000002");
  model.on_server(b, false);
  EXPECT_EQ(model.fleet_json()["active_server"], "0000000000000001");
  model.on_server(a, false);
  EXPECT_TRUE(model.fleet_json()["active_server"].is_null());
}

TEST(FleetModel, RequestDetailCarriesTheExecutedStepsBranchesAndReplanReasons) {
  FleetModel model;
  auto s = test::web::status_of("r", 1, msg::RequestState::kExecuting, 10);
  msg::ExecutedStep e;
  e.revision = 1;
  e.step_id = 4;
  e.action = "lift";
  e.arguments = {"c1"};
  e.start = {100, 0};
  e.end = {102, 500000000};
  e.state = msg::NodeState::kDone;
  e.outcome = {.kind = msg::OutcomeKind::kBool, .flag = true};
  e.sensed = "isSpillable(c1)";
  s.executed.push_back(e);
  s.branches.push_back({.step_id = 5, .outcome = e.outcome, .revision = 1});
  s.effects.resize(3);
  model.on_status(s);
  s.revision = 2;
  s.reason = "the world changed";
  model.on_status(s);
  auto d = model.request_json("r");
  ASSERT_TRUE(d);
  EXPECT_EQ((*d)["state"], "executing");
  ASSERT_EQ((*d)["executed"].size(), 1u);
  EXPECT_EQ((*d)["executed"][0]["outcome"], "true");
  EXPECT_DOUBLE_EQ((*d)["executed"][0]["end"].get<double>(), 102.5);
  EXPECT_DOUBLE_EQ((*d)["duration"].get<double>(), 2.5);
  EXPECT_EQ((*d)["branches"][0]["step_id"], 5);
  model.on_plan([] {
    msg::Plan p;
    p.request_id = "r";
    p.revision = 2;
    p.nodes.resize(1);
    p.nodes[0].kind = msg::NodeKind::kGoal;
    return p;
  }());
  d = model.request_json("r");
  EXPECT_EQ((*d)["revisions"][0]["replan_reason"], "the world changed");
  // The server holding it went away.
  model.on_status_lost(1);
  EXPECT_TRUE(model.request_json("r")->at("writer_lost").get<bool>());
  model.on_status(s);
  EXPECT_FALSE(model.request_json("r")->at("writer_lost").get<bool>());
}

// A revision republished with other content is announced with its new hash; the hash ignores
// the stamp, the planning time and the motions (none of which the page shows).
TEST(FleetModel, APlanChangeCarriesTheContentHash) {
  std::mt19937 rng(4242);
  FleetModel model;
  auto p = test::web::random_plan(rng, "h", 3, 80);
  model.on_plan(p);
  const auto h1 = model.held_plan("h", 3).hash;
  ASSERT_NE(h1, 0u);
  auto seen = model.version();
  p.stamp.sec += 5;
  p.planning_time += 1;
  p.nodes[1].motion.joints.joint_names = {"j"};
  model.on_plan(p);
  EXPECT_EQ(model.held_plan("h", 3).hash, h1);
  // Any one field the page shows changes it: a seeded random node and field.
  for (int trial = 0; trial < 20; ++trial) {
    auto q = p;
    auto& n = q.nodes[rng() % q.nodes.size()];
    switch (trial % 4) {
      case 0:
        n.robot_id += "x";
        break;
      case 1:
        n.step_id += 1;
        break;
      case 2:
        n.sensed += "y";
        break;
      case 3:
        n.arguments.push_back("z");
        break;
    }
    seen = model.version();
    model.on_plan(q);
    const auto c = model.wait_changes(seen, 0ms);
    ASSERT_FALSE(c.changes.empty());
    EXPECT_EQ(c.changes.back().kind, "plan");
    EXPECT_NE(c.changes.back().hash, h1) << "trial " << trial;
    EXPECT_EQ(c.changes.back().hash, model.held_plan("h", 3).hash);
    model.on_plan(p);
    EXPECT_EQ(model.held_plan("h", 3).hash, h1);
  }
}

namespace {

// Walks `plan` along first edges from the root: the node indices, root first.
std::vector<size_t> first_edge_path(const msg::Plan& plan) {
  std::vector<size_t> path = {0};
  while (!plan.nodes[path.back()].edges.empty())
    path.push_back(plan.nodes[path.back()].edges[0].child);
  return path;
}

}  // namespace

// A finished request known only from its final status (progress 0: the server replayed its
// journal without the plan, or kvp-web came up after the end) shows the progress it implies.
TEST(FleetModel, AFinalStatusWithoutProgressShowsWhatItImplies) {
  std::mt19937 rng(2718);
  for (int trial = 0; trial < 30; ++trial) {
    FleetModel model;
    const std::string id = "j/" + std::to_string(trial);
    const auto plan = test::web::long_plan(rng, id, 1, 20 + rng() % 200);
    const auto path = first_edge_path(plan);
    std::vector<size_t> actions;
    for (size_t i : path) {
      if (plan.nodes[i].kind == msg::NodeKind::kAction) actions.push_back(i);
    }
    ASSERT_GE(actions.size(), 3u);
    const size_t k = rng() % (actions.size() - 1);  // done steps; step k failed
    auto st = test::web::status_of(id, 1, msg::RequestState::kFailed, 10);
    for (size_t a = 0; a <= k; ++a) {
      msg::ExecutedStep e;
      e.revision = 1;
      e.step_id = plan.nodes[actions[a]].step_id;
      e.state = a < k ? msg::NodeState::kDone : msg::NodeState::kFailed;
      st.executed.push_back(e);
    }
    ASSERT_EQ(st.progress, 0.0f);
    const bool plan_held = trial % 3 != 0;
    if (plan_held) model.on_plan(plan);
    // Without the plan, the status's node list (when it carries one) says it.
    size_t listed_done = 0;
    if (!plan_held) {
      for (size_t i = 0; i < plan.nodes.size(); ++i) {
        const bool done = std::find(actions.begin(), actions.begin() + k, i) != actions.begin() + k;
        st.nodes.push_back(
            {plan.nodes[i].step_id, done ? msg::NodeState::kDone : msg::NodeState::kPending});
        listed_done += done;
      }
    }
    model.on_status(st);
    const double expected =
        plan_held ? static_cast<double>(k) / static_cast<double>(actions.size())  // left: k..end
                  : static_cast<double>(listed_done) / static_cast<double>(plan.nodes.size());
    const auto list = model.requests_json();
    ASSERT_EQ(list.size(), 1u);
    EXPECT_NEAR(list[0]["progress"].get<double>(), expected, 1e-6)
        << "trial " << trial << ", " << k << " of " << actions.size() << " done";
    EXPECT_NEAR((*model.request_json(id))["progress"].get<double>(), expected, 1e-6);

    // The same request SUCCEEDED: 100 %, plan or not.
    st.state = msg::RequestState::kSucceeded;
    model.on_status(st);
    EXPECT_EQ(model.requests_json()[0]["progress"].get<double>(), 1.0);
    // A live request at 0 % is at 0 %; a reported progress is kept.
    st.state = msg::RequestState::kExecuting;
    model.on_status(st);
    EXPECT_EQ(model.requests_json()[0]["progress"].get<double>(), 0.0);
    st.state = msg::RequestState::kCanceled;
    st.progress = 0.25f;
    model.on_status(st);
    EXPECT_NEAR(model.requests_json()[0]["progress"].get<double>(), 0.25, 1e-6);
  }
}
