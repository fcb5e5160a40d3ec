// The soak test of issue 12: both scenarios end to end over and over, every process (the test's
// client too) on a copy of the loopback configuration that drops 20 % (then 40 %) of the
// packets it sends. Evidence of exactly-once: every agent's execution log, where no step (request,
// revision, step id) may appear twice. Bounded: every run has a limit and the test stops by
// itself. DDS domains 160-169. `ctest -L soak`.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "soak.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

std::string report(const test::SoakResult& r) {
  std::string out;
  if (r.sim_restart_failed) out += "  the simulator could not be restarted for the next run\n";
  for (size_t i = 0; i < r.runs.size(); ++i) {
    const auto& run = r.runs[i];
    out += fmt::format("  run {}: {} r{} {:.1f} s {}\n", i,
                       run.ended ? std::to_string(static_cast<int>(run.state)) : "no end",
                       run.revision, run.seconds, run.reason);
  }
  for (const auto& s : r.repeated) out += "  executed twice: " + s + "\n";
  return out;
}

}  // namespace

TEST(Soak, ForceSensingAt20PercentLossSucceedsTenTimesWithNoStepTwice) {
  const auto s = test::force_sensing_scenario();
  const auto r = test::soak(s, test::robust_fleet(s, 160, 200, 100), 10, 120s);
  ASSERT_TRUE(r.started);
  EXPECT_EQ(r.succeeded(), 10) << report(r);
  EXPECT_TRUE(r.repeated.empty()) << report(r);
}

TEST(Soak, MobileManipulationAt20PercentLossSucceedsTenTimesWithNoStepTwice) {
  const auto s = test::mobile_manipulation_scenario();
  const auto r = test::soak(s, test::robust_fleet(s, 161, 200, 200), 10, 180s);
  ASSERT_TRUE(r.started);
  EXPECT_EQ(r.succeeded(), 10) << report(r);
  EXPECT_TRUE(r.repeated.empty()) << report(r);
}

TEST(Soak, ForceSensingAt40PercentLossEndsEveryRunAndRunsNoStepTwice) {
  const auto s = test::force_sensing_scenario();
  const auto r = test::soak(s, test::robust_fleet(s, 162, 400, 100), 10, 180s);
  ASSERT_TRUE(r.started);
  EXPECT_GE(r.succeeded(), 9) << report(r);
  EXPECT_EQ(r.hung(), 0) << report(r);
  for (const auto& run : r.runs) {
    if (run.ended && run.state != msg::RequestState::kSucceeded) {
      EXPECT_EQ(run.state, msg::RequestState::kFailed) << report(r);
      EXPECT_FALSE(run.reason.empty()) << report(r);
    }
  }
  EXPECT_TRUE(r.repeated.empty()) << report(r);
}

// Two busy processes beside the deployment on this 2-core box: with the settings documented for
// a loaded machine (server/README.md, "Supervision settings"), no live agent is declared lost:
// every run succeeds in its first revision (a lost agent would fail or replan it).
TEST(Soak, UnderTwoCpuHogsNoLiveAgentIsDeclaredLost) {
  std::vector<test::ChildProcess> hogs;
  for (int i = 0; i < 2; ++i) {
    auto hog = test::ChildProcess::spawn({"/bin/sh", "-c", "while :; do :; done"});
    ASSERT_TRUE(hog);
    hogs.push_back(std::move(*hog));
  }
  const auto s = test::force_sensing_scenario();
  const auto r = test::soak(s, test::robust_fleet(s, 163, 0, 200), 20, 120s);
  ASSERT_TRUE(r.started);
  EXPECT_EQ(r.succeeded(), 20) << report(r);
  EXPECT_EQ(r.replans(), 0) << report(r);
  EXPECT_TRUE(r.repeated.empty()) << report(r);
}
