// The planning core without DDS: the scenario domains from deploy/, plans exported with agent
// roles, sensing steps and branch nodes, bad requests answered with reasons, replanning from an
// executed history.

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "server/core/planning_core.h"

using namespace kvp::server::core;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kDeploy = KVP_DEPLOY_DIR;

CoreConfig config() {
  CoreConfig c;
  c.domains.push_back({"mobile_manipulation",
                       kDeploy + "/domains/mobile_manipulation.kvp",
                       {{"moveCloseTo", Role::kBase},
                        {"perceive", Role::kBase},
                        {"pickUp", Role::kArm},
                        {"putDown", Role::kArm},
                        {"checkFreeSpaceOnTable", Role::kArm},
                        {"checkFreeSpaceOnObject", Role::kArm}}});
  c.domains.push_back({"force_sensing",
                       kDeploy + "/domains/force_sensing.kvp",
                       {{"grasp", Role::kArm},
                        {"lift", Role::kForceSensor},
                        {"transferFast", Role::kArm},
                        {"transferUpright", Role::kArm},
                        {"putDown", Role::kArm}}});
  return c;
}

const PlanningCore& core() {
  static PlanningCore c = [] {
    auto made = PlanningCore::create(config());
    if (!made) throw std::runtime_error(made.error());
    return std::move(*made);
  }();
  return c;
}

int count(const Plan& p, Node::Kind kind) {
  int n = 0;
  for (const auto& node : p.nodes) n += node.kind == kind;
  return n;
}

// Every edge goes to a later node; every node but the root has a parent.
void expect_well_formed(const Plan& p) {
  std::vector<int> parents(p.nodes.size(), 0);
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    for (const auto& e : p.nodes[i].edges) {
      ASSERT_GT(e.child, i);
      ASSERT_LT(e.child, p.nodes.size());
      parents[e.child]++;
    }
    if (p.nodes[i].kind == Node::Kind::kAction) {
      EXPECT_EQ(p.nodes[i].edges.size(), 1u);
      EXPECT_NE(p.nodes[i].role, Role::kNone) << p.nodes[i].action;
    }
  }
  for (size_t i = 1; i < p.nodes.size(); ++i) EXPECT_GT(parents[i], 0) << "node " << i;
}

}  // namespace

TEST(PlanningCore, StackingPlanIsLinearWithRoles) {
  auto plan = core().plan({.request_id = "s3",
                           .domain = "mobile_manipulation",
                           .problem = read(kDeploy + "/domains/problems/stacking-03.kvp")});
  ASSERT_EQ(plan.status, Status::kSolved) << plan.reason;
  expect_well_formed(plan);
  EXPECT_EQ(count(plan, Node::Kind::kBranch), 0);
  EXPECT_EQ(count(plan, Node::Kind::kGoal), 1);
  int pickups = 0;
  for (const auto& n : plan.nodes) pickups += n.action == "pickUp";
  EXPECT_EQ(pickups, 5);  // 2n - 1
  EXPECT_FALSE(plan.dot.empty());
}

TEST(PlanningCore, ForceSensingBranchesOnTheSensedSpillability) {
  auto plan = core().plan({.request_id = "f2",
                           .domain = "force_sensing",
                           .problem = read(kDeploy + "/domains/problems/force-02.kvp")});
  ASSERT_EQ(plan.status, Status::kSolved) << plan.reason;
  expect_well_formed(plan);
  EXPECT_GE(count(plan, Node::Kind::kBranch), 2);
  for (const auto& n : plan.nodes) {
    if (n.action == "lift") {
      EXPECT_EQ(n.role, Role::kForceSensor);
      EXPECT_EQ(n.sensed, "isSpillable(" + n.arguments[0] + ")");
    }
    if (n.kind == Node::Kind::kBranch) {
      ASSERT_EQ(n.edges.size(), 2u);
      EXPECT_EQ(n.edges[0].outcome.kind, OutcomeKind::kBool);
      EXPECT_NE(n.sensed.find("isSpillable"), std::string::npos);
    }
  }
}

TEST(PlanningCore, BadRequestsAreAnsweredWithAReason) {
  auto unknown = core().plan({.request_id = "x", .domain = "nope", .problem = "x"});
  EXPECT_EQ(unknown.status, Status::kInvalid);
  EXPECT_NE(unknown.reason.find("unknown domain 'nope'"), std::string::npos);

  auto syntax = core().plan({.request_id = "bad-syntax",
                             .domain = "force_sensing",
                             .problem = "problem p for force_sensing\nobjects:\n  c1 : \n"});
  EXPECT_EQ(syntax.status, Status::kInvalid);
  EXPECT_NE(syntax.reason.find("request:bad-syntax:"), std::string::npos) << syntax.reason;

  auto problem = read(kDeploy + "/domains/problems/force-02.kvp");
  const auto pos = problem.find("K(on(c1, target))");
  ASSERT_NE(pos, std::string::npos);
  problem.replace(pos, 17, "K(on(c9, target))");
  auto unknown_object =
      core().plan({.request_id = "obj", .domain = "force_sensing", .problem = problem});
  EXPECT_EQ(unknown_object.status, Status::kInvalid);
  EXPECT_NE(unknown_object.reason.find("c9"), std::string::npos) << unknown_object.reason;
}

TEST(PlanningCore, CancelFlagStopsPlanning) {
  std::atomic<bool> cancel{true};
  auto plan = core().plan({.request_id = "c",
                           .domain = "mobile_manipulation",
                           .problem = read(kDeploy + "/domains/problems/stacking-08.kvp"),
                           .cancel = &cancel});
  EXPECT_EQ(plan.status, Status::kCanceled);
}

TEST(PlanningCore, ReplansFromTheExecutedHistory) {
  const auto problem = read(kDeploy + "/domains/problems/force-02.kvp");
  auto first = core().plan({.request_id = "f", .domain = "force_sensing", .problem = problem});
  ASSERT_EQ(first.status, Status::kSolved);
  // Run the first plan's steps up to and including the first lift, sensing "spillable".
  std::vector<ExecutedStep> history;
  uint32_t node = 0;
  while (first.nodes[node].kind == Node::Kind::kAction) {
    const auto& n = first.nodes[node];
    Outcome o;
    if (n.action == "lift") o = {OutcomeKind::kBool, true, ""};
    history.push_back({n.action, n.arguments, o});
    if (n.action == "lift") break;
    node = n.edges[0].child;
  }
  ASSERT_EQ(history.back().action, "lift");
  auto replan = core().plan(
      {.request_id = "f", .domain = "force_sensing", .problem = problem, .history = history});
  ASSERT_EQ(replan.status, Status::kSolved) << replan.reason;
  expect_well_formed(replan);
  // The lifted container is known spillable: it moves upright, with no branch on it.
  const std::string lifted = history.back().arguments[0];
  bool upright = false;
  for (const auto& n : replan.nodes) {
    EXPECT_FALSE(n.action == "grasp" && n.arguments[0] == lifted);
    if (n.kind == Node::Kind::kBranch) {
      EXPECT_NE(n.sensed, "isSpillable(" + lifted + ")");
    }
    upright |= n.action == "transferUpright" && n.arguments[0] == lifted;
  }
  EXPECT_TRUE(upright);
}

TEST(PlanningCore, RejectsADomainWithAnUnmappedAction) {
  auto c = config();
  c.domains[1].roles.erase("lift");
  auto made = PlanningCore::create(c);
  ASSERT_FALSE(made);
  EXPECT_NE(made.error().find("lift"), std::string::npos);
}

namespace {

// Answers every extern with one value and counts the calls: shows which oracle the core asks.
class ConstantOracle : public kvp::knowledge::ExternOracle {
 public:
  ConstantOracle(bool value, std::atomic<int>& calls) : value_(value), calls_(calls) {}
  std::optional<kvp::knowledge::StateFootprint> footprint(
      const kvp::knowledge::Task&, kvp::knowledge::ExternAtomId) const override {
    return kvp::knowledge::StateFootprint{};  // reads nothing: one call per extern atom
  }
  kvp::knowledge::ExternResult evaluate(const kvp::knowledge::Task&, kvp::knowledge::ExternAtomId,
                                        const kvp::knowledge::KnowledgeState&) override {
    calls_.fetch_add(1);
    return {value_, "constant"};
  }

 private:
  bool value_;
  std::atomic<int>& calls_;
};

CoreConfig with_oracle(bool value, std::atomic<int>& calls) {
  auto c = config();
  c.domains[0].oracle = [value, &calls](const kvp::knowledge::Task&,
                                        const kvp::knowledge::ast::Problem&)
      -> std::expected<std::unique_ptr<kvp::knowledge::ExternOracle>, std::string> {
    return std::make_unique<ConstantOracle>(value, calls);
  };
  return c;
}

}  // namespace

TEST(PlanningCore, TheDomainsOracleFactoryAnswersTheExterns) {
  const auto problem = read(kDeploy + "/domains/problems/stacking-02.kvp");
  std::atomic<int> calls{0};
  auto yes = PlanningCore::create(with_oracle(true, calls));
  ASSERT_TRUE(yes) << yes.error();
  auto solved = yes->plan({.request_id = "y", .domain = "mobile_manipulation", .problem = problem});
  ASSERT_EQ(solved.status, Status::kSolved) << solved.reason;
  EXPECT_GT(calls.load(), 0);
  // The payload of the extern* precondition (isReachableLocation) reaches the moveCloseTo steps.
  for (const auto& n : solved.nodes) {
    if (n.action == "moveCloseTo") {
      ASSERT_EQ(n.payloads.size(), 1u);
      EXPECT_NE(n.payloads[0].find("constant"), std::string::npos);
    }
  }

  // Nothing reachable, visible or free: the same problem has no plan, whatever its own rules.
  std::atomic<int> none{0};
  auto no = PlanningCore::create(with_oracle(false, none));
  ASSERT_TRUE(no);
  auto unsolved =
      no->plan({.request_id = "n", .domain = "mobile_manipulation", .problem = problem});
  EXPECT_NE(unsolved.status, Status::kSolved);
  EXPECT_GT(none.load(), 0);
}

TEST(PlanningCore, AnOracleFactoryErrorMakesTheRequestInvalid) {
  auto c = config();
  c.domains[0].oracle = [](const kvp::knowledge::Task&, const kvp::knowledge::ast::Problem&)
      -> std::expected<std::unique_ptr<kvp::knowledge::ExternOracle>, std::string> {
    return std::unexpected("location s_b1 is inside table T1");
  };
  auto made = PlanningCore::create(c);
  ASSERT_TRUE(made);
  auto plan = made->plan({.request_id = "w",
                          .domain = "mobile_manipulation",
                          .problem = read(kDeploy + "/domains/problems/stacking-02.kvp")});
  EXPECT_EQ(plan.status, Status::kInvalid);
  EXPECT_NE(plan.reason.find("inside table T1"), std::string::npos) << plan.reason;
}

TEST(PlanningCore, AGoalOnlyRequestPlansFromTheStandingProblem) {
  auto c = config();
  c.domains[1].standing_problem = read(kDeploy + "/domains/problems/force-02.kvp");
  c.domains[1].standing_problem_file = "force-02.kvp";
  auto made = PlanningCore::create(c);
  ASSERT_TRUE(made) << made.error();
  auto plan = made->plan(
      {.request_id = "g", .domain = "force_sensing", .goal = "K(on(c2, target)) & K(handEmpty)"});
  ASSERT_EQ(plan.status, Status::kSolved) << plan.reason;
  expect_well_formed(plan);
  bool moves_c2 = false;
  for (const auto& n : plan.nodes) {
    for (const auto& a : n.arguments) EXPECT_NE(a, "c1") << n.action;  // c1 is not in the goal
    moves_c2 |= n.action == "grasp" && n.arguments[0] == "c2";
  }
  EXPECT_TRUE(moves_c2);

  auto unknown =
      made->plan({.request_id = "g2", .domain = "force_sensing", .goal = "K(on(c7, target))"});
  EXPECT_EQ(unknown.status, Status::kInvalid);
  EXPECT_NE(unknown.reason.find("c7"), std::string::npos) << unknown.reason;

  auto syntax = made->plan({.request_id = "g3", .domain = "force_sensing", .goal = "K(on(c1,"});
  EXPECT_EQ(syntax.status, Status::kInvalid);
  EXPECT_NE(syntax.reason.find("request:g3:goal:"), std::string::npos) << syntax.reason;

  auto no_standing =
      made->plan({.request_id = "g4", .domain = "mobile_manipulation", .goal = "K(handEmpty)"});
  EXPECT_EQ(no_standing.status, Status::kInvalid);
  EXPECT_NE(no_standing.reason.find("no standing problem"), std::string::npos)
      << no_standing.reason;
}

TEST(PlanningCore, ABadStandingProblemIsRejectedAtCreation) {
  auto c = config();
  c.domains[1].standing_problem = "problem p for force_sensing\nobjects:\n  c1 : nothing\n";
  c.domains[1].standing_problem_file = "standing.kvp";
  auto made = PlanningCore::create(c);
  ASSERT_FALSE(made);
  EXPECT_NE(made.error().find("standing.kvp"), std::string::npos) << made.error();
}

TEST(PlanningCore, TheWorldOverrulesKnowledgeItContradicts) {
  auto c = config();
  c.domains[1].object_at = "on";
  auto made = PlanningCore::create(c);
  ASSERT_TRUE(made) << made.error();
  const auto problem = read(kDeploy + "/domains/problems/force-02.kvp");
  Request r{.request_id = "w", .domain = "force_sensing", .problem = problem};
  // Seen where the knowledge has them, or at a location it does not know: nothing to correct.
  r.seen = {{"c1", {"source"}}, {"c2", {"source"}}, {"nobody", {"target"}}};
  EXPECT_FALSE(made->contradiction(r));
  // Someone moved c2 to the target already.
  r.seen = {{"c1", {"source"}}, {"c2", {"target"}}};
  auto why = made->contradiction(r);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "c2 is at target, not at source");
  auto plan = made->plan(r);
  ASSERT_EQ(plan.status, Status::kSolved) << plan.reason;
  ASSERT_EQ(plan.world_corrections.size(), 1u);
  for (const auto& n : plan.nodes) {
    for (const auto& a : n.arguments) EXPECT_NE(a, "c2") << n.action;  // nothing left to do on c2
  }
  // A domain without object_at ignores the world.
  r.domain = "mobile_manipulation";
  r.problem = read(kDeploy + "/domains/problems/stacking-02.kvp");
  EXPECT_FALSE(made->contradiction(r));
}

TEST(PlanningCore, TheWorldCheckKeepsNoStaleProblemWhenARequestIdComesBackWithAnother) {
  auto c = config();
  c.domains[1].object_at = "on";
  auto made = PlanningCore::create(c);
  ASSERT_TRUE(made) << made.error();
  Request r{.request_id = "again",
            .domain = "force_sensing",
            .problem = read(kDeploy + "/domains/problems/force-02.kvp")};
  r.seen = {{"c3", {"target"}}};
  EXPECT_FALSE(made->contradiction(r));  // force-02 has no c3
  EXPECT_FALSE(made->contradiction(r));  // the kept compiled problem: still none
  r.problem = read(kDeploy + "/domains/problems/force-03.kvp");
  auto why = made->contradiction(r);  // same id, another problem: compiled afresh
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "c3 is at target, not at source");
}

TEST(PlanningCore, AFunctionRelationIsCorrectedToo) {
  auto c = config();
  c.domains[0].object_at = "getObjectLocation";
  auto made = PlanningCore::create(c);
  ASSERT_TRUE(made);
  Request r{.request_id = "m",
            .domain = "mobile_manipulation",
            .problem = read(kDeploy + "/domains/problems/stacking-02.kvp")};
  // stacking-02: b1 starts at s_b1; seen on a parking place.
  r.seen = {{"b1", {"p_b1"}}};
  auto why = made->contradiction(r);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "b1 is at p_b1, not at s_b1");
  // Seen at two coinciding locations, one of them the known one: consistent.
  r.seen = {{"b1", {"g_b2", "s_b1"}}};
  EXPECT_FALSE(made->contradiction(r));
}

// Issue 17, item 4: an error in a goal-only request names the request's goal, with the line and
// column in the goal text as sent (request:ID:goal:L:C), never the server's standing problem
// file; errors in a sent problem name request:ID:L:C. No reply names a server-side path.
TEST(PlanningCore, ErrorsNameTheRequestNeverTheServersFiles) {
  auto c = config();
  const std::string standing_file = kDeploy + "/domains/problems/force-03.kvp";
  c.domains[1].standing_problem = read(standing_file);
  c.domains[1].standing_problem_file = standing_file;
  auto made = PlanningCore::create(c);
  ASSERT_TRUE(made) << made.error();
  struct Case {
    Request request;
    std::string position;  // what the reason must start with
  };
  const std::vector<Case> cases = {
      // An unknown object: found when compiling, on the goal's line 1, column 6.
      {{.request_id = "g1", .domain = "force_sensing", .goal = "K(on(c9, target))"},
       "request:g1:goal:1:6:"},
      // The same on the goal's second line.
      {{.request_id = "g2",
        .domain = "force_sensing",
        .goal = "K(on(c1, target)) &\n  K(on(c9, target))"},
       "request:g2:goal:2:8:"},
      // A syntax error at the end of the goal's first line.
      {{.request_id = "g3", .domain = "force_sensing", .goal = "K(on(c1,"}, "request:g3:goal:1:"},
      // A sent problem: its own positions.
      {{.request_id = "p1",
        .domain = "force_sensing",
        .problem = "problem p for force_sensing\nobjects:\n  c1 : nothing\n"},
       "request:p1:4:1:"},
  };
  for (const auto& k : cases) {
    auto plan = made->plan(k.request);
    EXPECT_EQ(plan.status, Status::kInvalid) << k.request.request_id;
    EXPECT_EQ(plan.reason.rfind(k.position, 0), 0u) << plan.reason;
    EXPECT_EQ(plan.reason.find("force-03"), std::string::npos) << plan.reason;
    EXPECT_EQ(plan.reason.find(kDeploy), std::string::npos) << plan.reason;
    EXPECT_EQ(plan.reason.find("/work"), std::string::npos) << plan.reason;
    // The world check answers nothing for a bad request (plan() says why), and leaks nothing.
    auto why = made->contradiction(k.request);
    if (why) {
      EXPECT_EQ(why->find(kDeploy), std::string::npos) << *why;
    }
  }
}
