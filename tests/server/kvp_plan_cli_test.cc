// kvp-plan on PDDL files and with geometry (runs the built binary): exit status, output forms,
// motions and the glTF of swept volumes, and bad input with file:line:column.
#include <gtest/gtest.h>

#include "command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using CliRun = kvp::test::CommandRun;

CliRun run(const std::string& args) {
  return kvp::test::run_command(std::string(KVP_PLAN_BIN) + " " + args);
}

const std::string kDeploy = KVP_DEPLOY_DIR;
const std::string kPddl = KVP_PDDL_DATA_DIR;

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("kvp_plan_cli_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(KvpPlanPddl, ASensingDomainGivesABranchingPlan) {
  const auto files = kPddl + "/sense_domain.pddl " + kPddl + "/sense_problem.pddl";
  CliRun text = run(files);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("is true:"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("is false:"), std::string::npos) << text.out;

  CliRun json = run(files + " --format json");
  ASSERT_EQ(json.status, 0) << json.out;
  auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["schema"], "kvp-plan-1");
  EXPECT_EQ(j["status"], "solved");
  EXPECT_GE(j["details"]["size"]["branch_points"].get<int>(), 1);
  EXPECT_TRUE(j["details"]["validation"].is_object());
  int branches = 0;
  for (const auto& n : j["nodes"]) branches += n["kind"] == "branch";
  EXPECT_GE(branches, 1);

  CliRun dot = run(files + " --format dot");
  ASSERT_EQ(dot.status, 0);
  EXPECT_EQ(dot.out.rfind("digraph", 0), 0u) << dot.out;
}

TEST(KvpPlanPddl, SyntaxErrorsNameFileLineAndColumn) {
  CliRun r = run(kPddl + "/bad_unclosed.pddl " + kPddl + "/sense_problem.pddl");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("bad_unclosed.pddl:"), std::string::npos) << r.out;
  CliRun geometry = run(kPddl + "/sense_domain.pddl " + kPddl + "/sense_problem.pddl --geometry");
  EXPECT_EQ(geometry.status, 2);
  EXPECT_NE(geometry.out.find("not to PDDL"), std::string::npos) << geometry.out;
}

TEST(KvpPlanGeometry, TheScenarioWorldGivesMotionsAndTheirSweptVolumes) {
  const auto glb = (std::filesystem::temp_directory_path() / "kvp_plan_cli_mm2.glb").string();
  std::filesystem::remove(glb);
  CliRun r = run(kDeploy + "/domains/mobile_manipulation.kvp " + kDeploy +
                 "/domains/problems/stacking-03.kvp --world " + kDeploy +
                 "/scenarios/mobile_manipulation.yaml --validate --gltf " + glb);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("validation: valid"), std::string::npos) << r.out;
  const auto motions = r.out.find("motions (");
  ASSERT_NE(motions, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("moveCloseTo(s_b1): base to (", motions), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("arm 5 joints", motions), std::string::npos) << r.out;
  ASSERT_TRUE(std::filesystem::exists(glb));
  EXPECT_GT(std::filesystem::file_size(glb), 1000u);
}

TEST(KvpPlanGeometry, BadWorldFilesAreRejectedNamingTheElement) {
  const auto problem =
      kDeploy + "/domains/mobile_manipulation.kvp " + kDeploy + "/domains/problems/stacking-03.kvp";
  // b2 (at s_b2) and b3 (at s_b3) placed in the same spot.
  std::ifstream in(kDeploy + "/scenarios/mobile_manipulation.yaml");
  std::string world((std::istreambuf_iterator<char>(in)), {});
  const auto s_b3 = world.find("{name: s_b3, pose: [1.0, 0.0, 0.175]}");
  ASSERT_NE(s_b3, std::string::npos);
  world.replace(s_b3, 38, "{name: s_b3, pose: [1.0, 0.0, 0.130]}");
  CliRun overlap = run(problem + " --world " + temp_file("overlap.yaml", world));
  EXPECT_EQ(overlap.status, 2) << overlap.out;
  EXPECT_NE(overlap.out.find("b2"), std::string::npos) << overlap.out;
  EXPECT_NE(overlap.out.find("b3"), std::string::npos) << overlap.out;

  CliRun bad_pose = run(problem + " --world " +
                        temp_file("bad_pose.yaml", "locations:\n  - {name: s_b1, pose: [1.0]}\n"));
  EXPECT_EQ(bad_pose.status, 2);
  EXPECT_NE(bad_pose.out.find("bad_pose.yaml:2:"), std::string::npos) << bad_pose.out;
  EXPECT_NE(bad_pose.out.find("s_b1"), std::string::npos) << bad_pose.out;
}
