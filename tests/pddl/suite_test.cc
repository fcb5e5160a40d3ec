// Every instance of the CLG benchmark suite (read in place from ../shared/data) must load.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "knowledge/pddl/load.h"

namespace kvp::pddl {
namespace {

struct Instance {
  std::string family, name, domain, problem;
};

std::string suite_dir() { return std::string(KVP_SHARED_DATA) + "/contingent-clg"; }

std::vector<Instance> suite_instances() {
  std::vector<Instance> out;
  std::ifstream in(suite_dir() + "/instances.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string suite;
    Instance i;
    std::getline(fields, suite, '\t');
    std::getline(fields, i.family, '\t');
    std::getline(fields, i.name, '\t');
    std::getline(fields, i.domain, '\t');
    std::getline(fields, i.problem, '\t');
    i.domain = suite_dir() + "/" + i.domain;
    i.problem = suite_dir() + "/" + i.problem;
    out.push_back(i);
  }
  return out;
}

TEST(SuiteTest, EveryInstanceLoadsOrFailsWithALocatedError) {
  if (!std::filesystem::exists(suite_dir() + "/instances.tsv")) {
    GTEST_SKIP() << "benchmark suite not found at " << suite_dir();
  }
  const auto instances = suite_instances();
  ASSERT_EQ(instances.size(), 80u);
  int loaded = 0;
  for (const Instance& i : instances) {
    auto input = load_pddl(i.domain, i.problem);
    if (i.name == "ms-05") {
      // The suite's minesweeper problem is truncated at its line 30 ("(oneof (mine-at p0-0)"
      // never closed): it must be rejected, at the place where the structure breaks.
      ASSERT_FALSE(input.has_value()) << i.name;
      EXPECT_EQ(input.error().file, i.problem);
      EXPECT_EQ(input.error().where.line, 34) << input.error().to_string();
      EXPECT_EQ(input.error().where.column, 9) << input.error().to_string();
      continue;
    }
    ASSERT_TRUE(input.has_value()) << i.name << ": " << input.error().to_string();
    EXPECT_FALSE(input->domain.actions.empty()) << i.name;
    EXPECT_FALSE(input->problem.init.empty()) << i.name;
    ++loaded;
  }
  EXPECT_EQ(loaded, 79);
}

}  // namespace
}  // namespace kvp::pddl
