// Failure explanations (knowledge/explain.h): the planner's reason says whether the search was
// complete and why no plan exists.
#include <fmt/format.h>

#include <algorithm>

#include "test_util.h"

namespace kvp::knowledge {
namespace {

using testing::compile_text;
using testing::domains_dir;

std::string stacking_problem(int n) {
  auto t = read_text_file(domains_dir() + fmt::format("/problems/stacking-{:02d}.kvp", n));
  EXPECT_TRUE(t);
  return *t;
}

std::string mm_domain() { return *read_text_file(domains_dir() + "/mobile_manipulation.kvp"); }

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

TEST(Explain, ForgottenHandEmptyIsNamed) {
  std::string p = stacking_problem(3);
  const std::string line = "  K(handEmpty)\n";
  auto at = p.find(line);  // the init line (the goal's K(handEmpty) ends with no newline)
  ASSERT_NE(at, std::string::npos);
  p.erase(at, line.size());
  auto c = compile_text(mm_domain(), p);
  SymbolicOracle oracle(c.oracle);
  PlanResult r = plan(c.task, oracle);
  ASSERT_EQ(r.status, PlanStatus::kUnsolvable);
  EXPECT_TRUE(r.explanation.search_complete);
  EXPECT_TRUE(contains(r.explanation.unreachable_goals, "K(handEmpty)")) << r.reason;
  EXPECT_TRUE(contains(r.explanation.unreachable_goals, "K(getObjectLocation(b1) = g_b1)"))
      << r.reason;
  EXPECT_EQ(r.explanation.missing, std::vector<std::string>{"K(handEmpty)"}) << r.reason;
  // Proven while grounding (no action can ever put a block down), so without search.
  EXPECT_NE(r.reason.find("can never hold"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("each becomes reachable with K(handEmpty) in the initial knowledge"),
            std::string::npos)
      << r.reason;
}

TEST(Explain, UnreachableStackNamesTheFailingCheck) {
  // The arm cannot serve b1's start: the oracle's reason appears with the extern.
  std::string p = stacking_problem(3) +
                  "\noracle:\n  default true\n  isReachableLocation(s_b1) = false payload \"no "
                  "collision-free IK at 1.23 m\"\n";
  auto c = compile_text(mm_domain(), p);
  SymbolicOracle oracle(c.oracle);
  PlanResult r = plan(c.task, oracle);
  ASSERT_EQ(r.status, PlanStatus::kUnsolvable) << r.reason;
  EXPECT_TRUE(r.explanation.search_complete);
  EXPECT_TRUE(r.explanation.unreachable_goals.empty()) << r.reason;
  EXPECT_TRUE(contains(r.explanation.blocked_goals, "K(getObjectLocation(b1) = g_b1)")) << r.reason;
  EXPECT_EQ(r.explanation.failed_externs,
            std::vector<std::string>{"isReachableLocation(s_b1): no collision-free IK at 1.23 m"})
      << r.reason;
  EXPECT_NE(r.reason.find("failed checks: isReachableLocation(s_b1): no collision-free IK at "
                          "1.23 m"),
            std::string::npos)
      << r.reason;
}

TEST(Explain, ProvenUnsolvableWithEveryGoalRelaxedReachable) {
  // setA needs b not known true, setB needs a not known true: one of them always comes second.
  auto c = compile_text(R"(domain trap
predicates:
  a
  b
action setA()
  preconds: !K(b)
  effects: add(Kf, a)
action setB()
  preconds: !K(a)
  effects: add(Kf, b)
)",
                        R"(problem t for trap
init:
  K(!a) K(!b)
goal:
  K(a) & K(b)
)");
  SymbolicOracle oracle(c.oracle);
  PlanResult r = plan(c.task, oracle);
  ASSERT_EQ(r.status, PlanStatus::kUnsolvable) << r.reason;
  EXPECT_TRUE(r.explanation.search_complete);
  EXPECT_TRUE(r.explanation.unreachable_goals.empty());
  EXPECT_TRUE(r.explanation.blocked_goals.empty());
  EXPECT_EQ(r.reason,
            "search space exhausted (complete search): no contingent plan exists; every goal "
            "condition is reachable when deletions and negative preconditions are ignored: the "
            "actions interfere");
}

TEST(Explain, ALimitSaysTheSearchWasIncomplete) {
  auto c = compile_text(mm_domain(), stacking_problem(10));
  SymbolicOracle oracle(c.oracle);
  PlannerOptions opt;
  opt.node_limit = 5;
  PlanResult r = plan(c.task, oracle, opt);
  ASSERT_EQ(r.status, PlanStatus::kLimitReached);
  EXPECT_FALSE(r.explanation.search_complete);
  EXPECT_EQ(r.reason.rfind("node limit reached (search incomplete)", 0), 0u) << r.reason;
}

}  // namespace
}  // namespace kvp::knowledge
