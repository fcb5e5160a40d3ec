// kvp-plan: exit status, JSON output, diagnostics (runs the built binary).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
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
  // The project's one plan form (idl/schema/kvp-plan-1.schema.json), figures in details.
  EXPECT_EQ(j["schema"], "kvp-plan-1");
  EXPECT_EQ(j["status"], "solved");
  const auto& stats = j["details"]["stats"];
  EXPECT_EQ(stats["branch_points"], 2);
  for (const char* k : {"search_time_s", "expanded", "generated", "plan_steps", "branch_points",
                        "peak_memory_bytes"})
    EXPECT_TRUE(stats.contains(k)) << k;
  EXPECT_EQ(j["nodes"][0]["kind"], "action");
  int branches = 0;
  for (const auto& n : j["nodes"]) branches += n["kind"] == "branch";
  EXPECT_EQ(branches, 2);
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
  EXPECT_EQ(j["status"], "limit");
  EXPECT_EQ(j["details"]["planner_status"], "limit_reached");
  EXPECT_TRUE(j["nodes"].empty());
}

// A file under the temp directory, unique per process, with `text`.
std::string temp_file(const std::string& name, const std::string& text) {
  auto path = std::filesystem::temp_directory_path() /
              ("kvp-cli-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(KvpPlan, ExplainJsonNamesAForgottenHandEmpty) {
  std::string p = slurp(kDir + "/problems/stacking-03.kvp");
  auto at = p.find("  K(handEmpty)\n");
  ASSERT_NE(at, std::string::npos);
  p.erase(at, std::string("  K(handEmpty)\n").size());
  std::string file = temp_file("no-hand.kvp", p);
  CliRun r = run(kDir + "/mobile_manipulation.kvp " + file + " --format json --explain");
  std::filesystem::remove(file);
  EXPECT_EQ(r.status, 1) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unsolvable");
  EXPECT_TRUE(j["details"]["explanation"]["search_complete"].get<bool>());
  EXPECT_EQ(j["details"]["explanation"]["missing"], nlohmann::json::array({"K(handEmpty)"}));
}

TEST(KvpPlan, ExplainNamesTheGeometricCheckOfAnUnreachableStack) {
  // b1 starts 1.6 m up, out of the arm's reach: the geometric oracle says why.
  std::string world = slurp(kDir + "/../scenarios/mobile_manipulation.yaml");
  const std::string from = "{name: s_b1, pose: [1.0, 1.0, 0.125]}";
  auto at = world.find(from);
  ASSERT_NE(at, std::string::npos);
  world.replace(at, from.size(), "{name: s_b1, pose: [1.0, 1.0, 1.60]}");
  std::string file = temp_file("high.yaml", world);
  CliRun r = run(kDir + "/mobile_manipulation.kvp " + kDir + "/problems/stacking-03.kvp --world " +
                 file + " --explain");
  std::filesystem::remove(file);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("search: complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("isReachableLocation(s_b1): no "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("goals blocked by extern checks that never held: "
                       "K(getObjectLocation(b1) = g_b1)"),
            std::string::npos)
      << r.out;
}

}  // namespace
