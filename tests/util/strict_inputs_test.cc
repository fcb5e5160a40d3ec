// Strict inputs (issue 17, item 3): a typo in any key of server.yaml, of a scenario or of a
// robot-model sidecar, and a value of the wrong type anywhere, is an error naming the file, the
// line and the column (and for keys the allowed list), instead of being ignored ("wrkers:",
// "objetcs:" loading as "0 objects") or reported as yaml-cpp's positionless "bad conversion".
// Typos are generated (seeded) for every key of the deployed files.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "command.h"
#include "drivers/sim/scenario.h"
#include "geometry/motion/urdf_loader.h"
#include "geometry/util/strict_yaml.h"
#include "server/shell/config.h"
#include "yaml_walk.h"

namespace kvp {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> all_keys(const test::Spots& spots) {
  std::vector<std::string> out;
  for (const auto& k : spots.keys) out.push_back(k.text);
  return out;
}

// The parsers under test, each as "text -> error message ('' when it loads)".
struct Format {
  std::string name;
  fs::path file;
  std::vector<std::string> free_maps;
  std::function<std::string(const std::string& text, const std::string& origin)> load;
};

// server.yaml is read from a file whose relative paths resolve against its folder: a scratch
// folder with links to the deployed domains and models.
class ScratchDeploy {
 public:
  ScratchDeploy() {
    dir_ = fs::temp_directory_path() / fmt::format("kvp-strict-{}", ::getpid());
    fs::create_directories(dir_);
    for (const char* sub : {"domains", "models"}) {
      fs::remove(dir_ / sub);
      fs::create_directory_symlink(fs::path(KVP_DEPLOY_DIR) / sub, dir_ / sub);
    }
  }
  ~ScratchDeploy() { fs::remove_all(dir_); }
  std::string write(const std::string& text) const {
    const auto path = (dir_ / "server.yaml").string();
    std::ofstream(path) << text;
    return path;
  }

 private:
  fs::path dir_;
};

std::vector<Format> formats(const ScratchDeploy& scratch) {
  std::vector<Format> out;
  out.push_back({"server.yaml",
                 fs::path(KVP_DEPLOY_DIR) / "server.yaml",
                 {"domains[].roles"},
                 [&scratch](const std::string& text, const std::string&) {
                   const auto path = scratch.write(text);
                   auto c = server::load_config(path);
                   if (c) return std::string();
                   // The scratch path stands for the file the test names.
                   std::string e = c.error();
                   if (e.starts_with(path)) e.replace(0, path.size(), "server.yaml");
                   return e;
                 }});
  const std::vector<std::string> scenario_free = {"objects[].attributes", "objects[].hidden",
                                                  "robots[].joints", "actions"};
  for (const auto& entry : fs::directory_iterator(fs::path(KVP_DEPLOY_DIR) / "scenarios")) {
    out.push_back({entry.path().filename().string(), entry.path(), scenario_free,
                   [](const std::string& text, const std::string& origin) {
                     auto s = drivers::sim::parse_scenario(text, origin);
                     return s ? std::string() : s.error().message;
                   }});
  }
  for (const auto& entry : fs::directory_iterator(fs::path(KVP_DEPLOY_DIR) / "models")) {
    if (!entry.path().string().ends_with(".kvp.yaml")) continue;
    fs::path urdf = entry.path();
    urdf.replace_extension().replace_extension(".urdf");
    out.push_back({entry.path().filename().string(),
                   entry.path(),
                   {"joint_limits", "chains"},
                   [urdf](const std::string& text, const std::string& origin) {
                     auto m =
                         geometry::parse_robot_model(read(urdf), urdf.parent_path(), text, origin);
                     return m ? std::string() : m.error().message;
                   }});
  }
  return out;
}

TEST(StrictInputs, TheDeployedFilesLoad) {
  ScratchDeploy scratch;
  for (const auto& f : formats(scratch)) {
    EXPECT_EQ(f.load(read(f.file), f.name), "") << f.name;
  }
}

TEST(StrictInputs, ATypoInAnyKeyIsAnErrorAtItsPositionWithTheAllowedKeys) {
  ScratchDeploy scratch;
  std::mt19937 rng(17);
  std::size_t tried = 0;
  for (const auto& f : formats(scratch)) {
    const std::string text = read(f.file);
    const auto spots = test::walk(text, f.free_maps);
    ASSERT_FALSE(spots.keys.empty()) << f.name;
    for (const auto& key : spots.keys) {
      const std::string bad = test::typo(key.text, rng, all_keys(spots));
      SCOPED_TRACE(fmt::format("{}: {} -> '{}'", f.name, key.path, bad));
      const std::string error = f.load(test::replaced(text, key, bad), f.name);
      ++tried;
      ASSERT_FALSE(error.empty()) << "accepted";
      EXPECT_TRUE(error.starts_with(
          fmt::format("{}:{}:{}: unknown key '{}'", f.name, key.line, key.column, bad)))
          << error;
      // The allowed list names the key meant.
      const auto allowed = error.find("allowed: ");
      ASSERT_NE(allowed, std::string::npos) << error;
      EXPECT_NE(error.find(key.text, allowed), std::string::npos) << error;
    }
  }
  EXPECT_GT(tried, 100u);
}

TEST(StrictInputs, AValueOfTheWrongTypeAnywhereIsAnErrorAtItsPosition) {
  ScratchDeploy scratch;
  std::size_t tried = 0;
  for (const auto& f : formats(scratch)) {
    const std::string text = read(f.file);
    for (const auto& value : test::walk(text, f.free_maps).scalars) {
      SCOPED_TRACE(fmt::format("{}: {} = {}", f.name, value.path, value.text));
      // Every value of these formats is a scalar or a list of scalars: a map is never right.
      const std::string error = f.load(test::replaced(text, value, "{wrong: 1}"), f.name);
      ++tried;
      ASSERT_FALSE(error.empty()) << "accepted";
      EXPECT_TRUE(error.starts_with(fmt::format("{}:{}:{}: ", f.name, value.line, value.column)))
          << error;
      EXPECT_NE(error.find("expected"), std::string::npos) << error;
    }
  }
  EXPECT_GT(tried, 100u);
}

TEST(StrictInputs, ANumberThatIsNotOneNamesTheTypeExpected) {
  ScratchDeploy scratch;
  const std::string text = read(fs::path(KVP_DEPLOY_DIR) / "server.yaml");
  const auto f = formats(scratch).front();
  for (const auto& value : test::walk(text, f.free_maps).scalars) {
    if (value.path != "workers" && value.path != "default_time_limit" &&
        value.path != "max_replans" && value.path != "dds.domain_id") {
      continue;
    }
    for (const char* bad : {"two", "-1", "1.5.2"}) {
      if (value.path == "default_time_limit" && std::string(bad) == "-1") continue;
      const std::string error = f.load(test::replaced(text, value, bad), f.name);
      EXPECT_TRUE(error.starts_with(fmt::format("server.yaml:{}:{}: {}: expected a", value.line,
                                                value.column,
                                                value.path.substr(value.path.rfind('.') + 1))))
          << error;
      EXPECT_NE(error.find(fmt::format("found '{}'", bad)), std::string::npos) << error;
      EXPECT_EQ(error.find("bad conversion"), std::string::npos) << error;
    }
  }
}

TEST(StrictInputs, ClosestKeyIsSuggested) {
  constexpr std::string_view allowed[] = {"workers", "world_sources", "robots"};
  EXPECT_EQ(util::closest("wrkers", allowed), "workers");
  EXPECT_EQ(util::closest("robot", allowed), "robots");
  EXPECT_EQ(util::closest("zzzz", allowed), "");
  const YAML::Node n = YAML::Load("workers: 2\nwrkers: 3\n");
  try {
    util::check_keys(n, allowed, "the top level");
    FAIL() << "accepted";
  } catch (const util::YamlError& e) {
    EXPECT_STREQ(e.what(),
                 "2:1: unknown key 'wrkers' in the top level (did you mean 'workers'?); allowed: "
                 "workers, world_sources, robots");
  }
}

TEST(StrictInputs, TheServerRefusesToStartWithoutAConfiguration) {
  const auto run = test::run_command(std::string(KVP_SERVER_BIN) + " --domain-id 201");
  EXPECT_NE(run.status, 0) << run.out;
  EXPECT_NE(run.out.find("--config"), std::string::npos) << run.out;
}

TEST(StrictInputs, TheServerReportsATypoInItsConfiguration) {
  ScratchDeploy scratch;
  const std::string text = read(fs::path(KVP_DEPLOY_DIR) / "server.yaml");
  const auto pos = text.find("\nworkers:");
  ASSERT_NE(pos, std::string::npos);
  std::string bad = text;
  bad.replace(pos + 1, 7, "wrkers");
  const auto path = scratch.write(bad);
  const auto run =
      test::run_command(fmt::format("{} --config {} --domain-id 201", KVP_SERVER_BIN, path));
  EXPECT_EQ(run.status, 2) << run.out;
  EXPECT_NE(run.out.find("unknown key 'wrkers'"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("did you mean 'workers'"), std::string::npos) << run.out;
}

TEST(StrictInputs, AnAgentForARobotNotInItsScenarioIsRefused) {
  const auto scenario = fs::path(KVP_DEPLOY_DIR) / "scenarios" / "force_sensing.yaml";
  const auto run =
      test::run_command(fmt::format("{} --robot lwr9 --role arm --scenario {} --domain-id 201",
                                    KVP_AGENT_BIN, scenario.string()));
  EXPECT_EQ(run.status, 2) << run.out;
  EXPECT_NE(run.out.find("lwr9"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("lwr1"), std::string::npos) << "names the scenario's robots: " << run.out;
  EXPECT_EQ(run.out.find("ready"), std::string::npos) << run.out;
}

TEST(StrictInputs, AnAgentForAnUnknownRoleIsRefused) {
  const auto scenario = fs::path(KVP_DEPLOY_DIR) / "scenarios" / "force_sensing.yaml";
  const auto run =
      test::run_command(fmt::format("{} --robot lwr1 --role gripper --scenario {} --domain-id 201",
                                    KVP_AGENT_BIN, scenario.string()));
  EXPECT_NE(run.status, 0) << run.out;
  EXPECT_NE(run.out.find("gripper"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("ready"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace kvp
