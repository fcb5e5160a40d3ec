// kvp-plan: exit status, JSON output, diagnostics (runs the built binary).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "command.h"

namespace {

using CliRun = kvp::test::CommandRun;

CliRun run(const std::string& args) {
  return kvp::test::run_command(std::string(KVP_PLAN_BIN) + " " + args);
}

const std::string kDir = KVP_DOMAINS_DIR;

TEST(KvpPlan, JsonOutputOfASolvedProblem) {
  CliRun r = run(kDir + "/force_sensing.kvp " + kDir + "/problems/force-02.kvp --format json");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["stats"]["branch_points"], 2);
  for (const char* k : {"search_time_s", "expanded", "generated", "plan_steps", "branch_points",
                        "peak_memory_bytes"})
    EXPECT_TRUE(j["stats"].contains(k)) << k;
  EXPECT_EQ(j["plan"]["nodes"][0]["type"], "step");
}

TEST(KvpPlan, DotAndTextAndValidation) {
  CliRun d = run(kDir + "/mobile_manipulation.kvp " + kDir +
                 "/problems/stacking-03.kvp --format dot --validate");
  ASSERT_EQ(d.status, 0) << d.out;
  EXPECT_NE(d.out.find("digraph plan {"), std::string::npos);
  EXPECT_NE(d.out.find("Goal!"), std::string::npos);
  EXPECT_NE(d.out.find("validation: valid"), std::string::npos);
  CliRun t = run(kDir + "/mobile_manipulation.kvp " + kDir + "/problems/stacking-02.kvp --stats");
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_NE(t.out.find("1. moveCloseTo("), std::string::npos);
  EXPECT_NE(t.out.find("status solved"), std::string::npos);
}

TEST(KvpPlan, BadInputExitsTwoWithPosition) {
  CliRun r = run(kDir + "/force_sensing.kvp " + kDir + "/mobile_manipulation.kvp");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("mobile_manipulation.kvp:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": error: expected 'problem'"), std::string::npos) << r.out;
  CliRun m = run("/nonexistent.kvp /nonexistent2.kvp");
  EXPECT_EQ(m.status, 2);
  CliRun u = run("--format xml a b");
  EXPECT_EQ(u.status, 2);
}

TEST(KvpPlan, NoPlanExitsOne) {
  // A time limit too small for stacking-10 to finish.
  CliRun r = run(kDir + "/mobile_manipulation.kvp " + kDir +
                 "/problems/stacking-10.kvp --time-limit 0.000001 --format json");
  EXPECT_EQ(r.status, 1) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "limit_reached");
  EXPECT_TRUE(j["plan"].is_null());
}

}  // namespace
