// process_age_s (server/tools/process_age.h): the age of this very process, from the kernel's
// record of its start. Static initialisation runs after the process was created, so the age
// is at least the time since then, and exec-to-static-init takes far less than 10 s.
#include "server/tools/process_age.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace {

const auto kStaticInit = std::chrono::steady_clock::now();

double since_static_init() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - kStaticInit).count();
}

TEST(ProcessAge, CountsFromTheProcessStartNotFromMain) {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double lower = since_static_init();
  const double age = kvp::server::tools::process_age_s();
  const double upper = since_static_init();
  // Clock ticks are 10 ms: allow one either way.
  EXPECT_GE(age, lower - 0.011);
  EXPECT_LT(age, upper + 10.0);
  EXPECT_GT(age, 0.25);
}

}  // namespace
