// Every binary answers --version with the version of the root CMakeLists.txt's project()
// (through the generated kvp/version.h), exit 0, and nothing else on stdout.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "command.h"
#include "kvp/version.h"

namespace kvp {
namespace {

TEST(Version, EveryBinaryPrintsTheProjectVersion) {
  std::stringstream list(KVP_BINARIES);  // "name=path,name=path,..."
  std::string entry;
  int binaries = 0;
  while (std::getline(list, entry, ',')) {
    const auto eq = entry.find('=');
    const std::string name = entry.substr(0, eq), path = entry.substr(eq + 1);
    const auto run = test::run_command(path + " --version");
    EXPECT_EQ(run.status, 0) << name << ": " << run.out;
    EXPECT_EQ(run.out, name + " " + KVP_VERSION + "\n") << name;
    ++binaries;
  }
  EXPECT_EQ(binaries, 6);
  EXPECT_STRNE(KVP_VERSION, "");
}

}  // namespace
}  // namespace kvp
