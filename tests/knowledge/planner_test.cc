// The contingent planner on the scenario domains and on small purpose-made tasks.
#include <gtest/gtest.h>

#include <atomic>

#include "knowledge/semantics.h"
#include "test_util.h"

namespace kvp::knowledge {
namespace {

using testing::compile_deploy;
using testing::compile_text;
using testing::count_steps_named;
using testing::plan_and_validate;

TEST(Planner, StackingSmallIsOptimalInPickUps) {
  for (int n : {1, 2, 3, 4, 6}) {
    auto c =
        compile_deploy("mobile_manipulation.kvp", fmt::format("problems/stacking-{:02d}.kvp", n));
    PlanResult r = plan_and_validate(c);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << n;
    EXPECT_EQ(r.plan.tree_size().stored_branches, 0) << n;
    EXPECT_EQ(count_steps_named(c.task, r.plan, "pickUp"), 2 * n - 1) << n;
  }
}

TEST(Planner, StackingIsDeterministic) {
  auto c = compile_deploy("mobile_manipulation.kvp", "problems/stacking-06.kvp");
  PlanResult a = plan_and_validate(c), b = plan_and_validate(c);
  ASSERT_EQ(a.status, PlanStatus::kSolved);
  EXPECT_EQ(a.plan.first_path(), b.plan.first_path());
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
}

// Goal order must come from the domain: the same task with the goals listed in reverse, and
// other stack shapes, are solved with the optimal number of pick-ups as well.
TEST(Planner, StackingOrderDoesNotDependOnGoalListing) {
  auto dom = testing::read_text_file(testing::domains_dir() + "/mobile_manipulation.kvp");
  auto prob = testing::read_text_file(testing::domains_dir() + "/problems/stacking-05.kvp");
  ASSERT_TRUE(dom && prob);
  std::string p = *prob;
  // Reverse the goal conjunction.
  size_t g = p.find("goal:");
  std::string goals = p.substr(g + 5);
  std::vector<std::string> parts;
  size_t pos = 0;
  while (true) {
    size_t amp = goals.find('&', pos);
    std::string part = goals.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
    parts.push_back(part);
    if (amp == std::string::npos) break;
    pos = amp + 1;
  }
  std::string reversed;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it)
    reversed += (reversed.empty() ? "" : " & ") + *it;
  p = p.substr(0, g + 5) + "\n" + reversed + "\n";
  auto c = compile_text(*dom, p);
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(count_steps_named(c.task, r.plan, "pickUp"), 9);
}

TEST(Planner, ForceSensingBranchesPerContainer) {
  for (int n : {1, 2, 4, 6}) {
    auto c = compile_deploy("force_sensing.kvp", fmt::format("problems/force-{:02d}.kvp", n));
    PlanResult r = plan_and_validate(c);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << n;
    TreeSize ts = r.plan.tree_size();
    // One observation per container on every path: 2^n leaves in the unfolded tree, but the
    // stored DAG stays linear in n thanks to sub-plan reuse.
    EXPECT_EQ(ts.leaves, static_cast<double>(1 << n)) << n;
    EXPECT_EQ(ts.stored_branches, n) << n;
    EXPECT_LE(ts.stored_steps, 5 * n) << n;
  }
}

const char* kSenseDomain = R"(domain sense
types: container
predicates: handEmpty lifted(?c : container) isSpillable(?c : container) moved(?c : container)
action lift(?c : container)
  preconds: K(handEmpty) & !K(lifted(?c))
  effects: add(Kf, lifted(?c)), add(Kw, isSpillable(?c))
action moveFast(?c : container)
  preconds: K(lifted(?c)) & K(!isSpillable(?c))
  effects: add(Kf, moved(?c))
action moveSlow(?c : container)
  preconds: K(lifted(?c))
  effects: add(Kf, moved(?c))
)";

TEST(Planner, NoBranchWhenTheGoalDoesNotNeedTheObservation) {
  // moveSlow works either way: sensing happens (lift) but the plan must not branch.
  auto c = compile_text(kSenseDomain, R"(problem p for sense
objects: c1 : container
init: K(handEmpty)
goal: K(moved(c1)))");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.plan.tree_size().stored_branches, 0);
}

TEST(Planner, BranchWhenTheGoalNeedsTheObservation) {
  auto c = compile_text(kSenseDomain, R"(problem p for sense
objects: c1 : container
init: K(handEmpty)
goal: Kw(isSpillable(c1)) & K(moved(c1)))");
  PlanResult r0 = plan_and_validate(c);
  ASSERT_EQ(r0.status, PlanStatus::kSolved);
  EXPECT_EQ(r0.plan.tree_size().stored_branches, 0);  // Kw suffices: still no branch
  auto c2 = compile_text(kSenseDomain, R"(problem p for sense
objects: c1 : container
init: K(handEmpty)
goal: K(moved(c1)) & K(!isSpillable(c1)) & K(lifted(c1))
oracle: default true)");
  // K(!isSpillable(c1)) cannot hold on the "spillable" branch: unsolvable.
  PlanResult r1 = plan_and_validate(c2);
  EXPECT_EQ(r1.status, PlanStatus::kUnsolvable);
}

TEST(Planner, BranchWhenOnlyTheObservationMakesTheGoalReachable) {
  // Without moveSlow's precondition on knowing the container spillable, no branch is needed;
  // with it, each outcome needs its own continuation.
  std::string d = kSenseDomain;
  d.replace(d.find("  preconds: K(lifted(?c))\n  effects: add(Kf, moved(?c))"),
            std::string("  preconds: K(lifted(?c))").size(),
            "  preconds: K(lifted(?c)) & K(isSpillable(?c))");
  auto c = compile_text(d, R"(problem p for sense
objects: c1 c2 : container
init: K(handEmpty)
goal: K(moved(c1)))");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  TreeSize ts = r.plan.tree_size();
  EXPECT_EQ(ts.stored_branches, 1);
  EXPECT_EQ(ts.leaves, 2);
  // c2 is not in the goal: it is neither lifted nor observed.
  for (const auto& n : r.plan.nodes())
    if (n.kind == PlanNode::Kind::kStep) {
      EXPECT_EQ(c.task.actions()[n.action].args[0],
                *std::find_if(c.task.actions()[n.action].args.begin(),
                              c.task.actions()[n.action].args.end(),
                              [&](ObjectId o) { return c.task.object_name(o) == "c1"; }));
    }
}

TEST(Planner, UnsolvableIsReportedAsUnsolvable) {
  // The only container cannot be grasped (oracle says so): exhausted, not timed out.
  auto c = compile_deploy("force_sensing.kvp", "problems/force-02.kvp");
  auto dom = testing::read_text_file(testing::domains_dir() + "/force_sensing.kvp");
  auto prob = testing::read_text_file(testing::domains_dir() + "/problems/force-02.kvp");
  ASSERT_TRUE(dom && prob);
  auto c2 = compile_text(*dom, *prob + "\noracle:\n  canGrasp(c2, ?t) = false\n");
  PlanResult r = plan_and_validate(c2);
  EXPECT_EQ(r.status, PlanStatus::kUnsolvable) << r.reason;
}

TEST(Planner, LimitsAndCancel) {
  auto c = compile_deploy("mobile_manipulation.kvp", "problems/stacking-10.kvp");
  PlannerOptions opt;
  opt.node_limit = 20;
  PlanResult r = plan_and_validate(c, opt);
  EXPECT_EQ(r.status, PlanStatus::kLimitReached);
  EXPECT_NE(r.reason.find("node limit"), std::string::npos);
  std::atomic<bool> cancel{true};
  PlannerOptions opt2;
  opt2.cancel = &cancel;
  PlanResult r2 = plan_and_validate(c, opt2);
  EXPECT_EQ(r2.status, PlanStatus::kLimitReached);
  EXPECT_EQ(r2.reason, "cancelled");
  PlannerOptions opt3;
  opt3.time_limit_s = 1e-9;
  PlanResult r3 = plan_and_validate(c, opt3);
  EXPECT_EQ(r3.status, PlanStatus::kLimitReached);
}

TEST(Planner, RunTimeVariablesFromKv) {
  auto c = compile_text(R"(domain find
types: object location
predicates: handEmpty inHand(?o : object)
functions: isCloseTo : location
           getObjectLocation(?o : object) : location
action locate(?o : object)
  preconds: !Kv(getObjectLocation(?o))
  effects: add(Kv, getObjectLocation(?o))
action moveCloseTo(?l : location)
  preconds: !K(isCloseTo = ?l)
  effects: add(Kf, isCloseTo = ?l)
action pickUp(?o : object, ?l : location)
  preconds: K(handEmpty) & K(getObjectLocation(?o) = ?l) & K(isCloseTo = ?l)
  effects: del(Kf, handEmpty), add(Kf, inHand(?o))
)",
                        R"(problem p for find
objects: box : object   l1 l2 : location
init: K(handEmpty), K(isCloseTo = l1)
goal: K(inHand(box)))");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  auto path = r.plan.first_path();
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(c.task.action_name(path[0]), "locate(box)");
  EXPECT_EQ(c.task.action_name(path[1]), "moveCloseTo([getObjectLocation(box)])");
  EXPECT_EQ(c.task.action_name(path[2]), "pickUp(box, [getObjectLocation(box)])");
  EXPECT_EQ(r.plan.tree_size().stored_branches, 0);
}

TEST(Planner, KxBranchesResolveByInference) {
  // The key is in exactly one of two drawers; looking into drawer a tells whether it is there.
  auto c = compile_text(R"(domain drawers
types: drawer
predicates: in(?d : drawer) have
action look(?d : drawer)
  preconds: !Kw(in(?d))
  effects: add(Kw, in(?d))
action take(?d : drawer)
  preconds: K(in(?d))
  effects: add(Kf, have)
)",
                        R"(problem p for drawers
objects: a b : drawer
init: Kx(in(a) | in(b))
goal: K(have))");
  PlanResult r = plan_and_validate(c);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  TreeSize ts = r.plan.tree_size();
  EXPECT_EQ(ts.stored_branches, 1);  // one look suffices: Kx gives the other drawer
  EXPECT_EQ(ts.leaves, 2);
}

TEST(Planner, InconsistentInitialKnowledgeIsInvalidInput) {
  auto c = compile_text(R"(domain d
types: t
predicates: p(?x : t)
action a(?x : t)
  preconds: K(p(?x))
  effects: none
)",
                        R"(problem q for d
objects: x y : t
init: K(!p(x)), K(!p(y)), Kx(p(x) | p(y))
goal: K(p(x)))");
  SymbolicOracle oracle(c.oracle);
  PlanResult r = plan(c.task, oracle);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
}

}  // namespace
}  // namespace kvp::knowledge
