// kvp-plan on PDDL (runs the built binary): the time and memory limits stop the run within
// their bounds, with the documented status and exit code; input errors in JSON carry the
// documented "input-error" status; stats are in the JSON. Wall time and peak resident memory
// are measured from outside (wait4), not taken from the tool's own report.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

struct CliRun {
  int exit_code = -1;
  double wall_s = 0;
  double peak_rss_mb = 0;
  std::string out;  // stdout
};

CliRun run_plan(const std::vector<std::string>& args) {
  CliRun r;
  int fds[2];
  if (pipe(fds) != 0) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 2);
    close(fds[0]);
    std::vector<char*> argv{const_cast<char*>(KVP_PLAN_BIN)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(KVP_PLAN_BIN, argv.data());
    _exit(127);
  }
  close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) r.out.append(buf, n);
  close(fds[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // KiB on Linux
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string clg(const std::string& instance, const std::string& file) {
  const std::string family = instance.rfind("clog", 0) == 0
                                 ? "clog"
                                 : instance.substr(0, instance.find_first_of("0123456789-"));
  std::string folder = family;  // RockSample8-14 is in rocksample/
  for (char& c : folder) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return std::string(KVP_SHARED_DATA) + "/contingent-clg/" + folder + "/" + instance + "/" + file;
}

// The CLG suite lives in ../shared/data beside the checkout; a clone without it skips these.
#define REQUIRE_CLG_SUITE()                                                             \
  if (!std::filesystem::is_directory(std::string(KVP_SHARED_DATA) + "/contingent-clg")) \
  GTEST_SKIP() << "no CLG suite at " << KVP_SHARED_DATA

// The slowest instances of the suite (wumpus20 and 25 take 12 and 47-51 s to solve here), so
// the limit, not a plan, ends the run; should a planner ever solve them in 2 s, pick harder
// ones.
TEST(KvpPlanPddlLimits, TimeLimitStopsWithinHalfASecond) {
  REQUIRE_CLG_SUITE();
  for (const char* instance : {"wumpus20", "wumpus25"}) {
    for (const double limit : {0.5, 2.0}) {
      const CliRun r = run_plan({clg(instance, "d.pddl"), clg(instance, "p.pddl"), "--format",
                                 "json", "--time-limit", std::to_string(limit)});
      EXPECT_EQ(r.exit_code, 3) << instance << " " << r.out;
      EXPECT_LE(r.wall_s, limit + 0.5) << instance << " limit " << limit;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["status"], "limit");
      EXPECT_NE(j["reason"].get<std::string>().find("time limit"), std::string::npos) << r.out;
      EXPECT_TRUE(j["nodes"].empty());
    }
  }
}

// 40 switches and a goal no state reaches (tests/pddl/data/switches_*.pddl): the search holds
// every one of its 2^40 states until the bound stops it (160 MB after about 4 s here). It was
// cloghuge, which grew past 1 GB at 60 s until the planner learnt to solve it (0.3 s). The
// watchdog samples every 10 ms, so the bound allows what can be allocated in a few samples.
TEST(KvpPlanPddlLimits, MemoryLimitStopsCleanlyNearTheBound) {
  const int limit_mb = 160;
  const std::string data = KVP_PDDL_TEST_DATA;
  const CliRun r =
      run_plan({data + "/switches_domain.pddl", data + "/switches_problem.pddl", "--format", "json",
                "--time-limit", "120", "--memory-limit", std::to_string(limit_mb)});
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_LE(r.peak_rss_mb, limit_mb * 1.25) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "limit");
  EXPECT_NE(j["reason"].get<std::string>().find("memory limit of 160 MB"), std::string::npos)
      << r.out;
  EXPECT_GT(j["details"]["stats"]["peak_rss_bytes"].get<double>(), limit_mb * 1048576.0) << r.out;
}

TEST(KvpPlanPddlLimits, JsonHasStatsAndDocumentedStatuses) {
  REQUIRE_CLG_SUITE();
  const CliRun solved = run_plan(
      {clg("ebtcs-10", "d.pddl"), clg("ebtcs-10", "p.pddl"), "--format", "json", "--stats"});
  ASSERT_EQ(solved.exit_code, 0) << solved.out;
  const auto j = nlohmann::json::parse(solved.out);
  EXPECT_EQ(j["status"], "solved");
  // kvp-plan writes the project's plan schema; the front end's figures are its details.
  EXPECT_EQ(j["schema"], "kvp-plan-1");
  EXPECT_GT(j["details"]["stats"]["peak_rss_bytes"].get<double>(), 0);
  EXPECT_GT(j["details"]["stats"]["expanded"].get<double>(), 0);
  EXPECT_TRUE(j["details"]["stats"].contains("planner_state_bytes"));

  // An input error: exit 2, an invalid plan with the location (the front end's "input-error").
  const CliRun bad = run_plan({std::string(KVP_PDDL_TEST_DATA) + "/bad_unclosed.pddl",
                               clg("ebtcs-10", "p.pddl"), "--format", "json"});
  EXPECT_EQ(bad.exit_code, 2);
  const auto e = nlohmann::json::parse(bad.out);
  EXPECT_EQ(e["status"], "invalid");
  EXPECT_EQ(e["details"]["pddl_status"], "input-error");
  EXPECT_EQ(e["error"]["line"], 7);
  EXPECT_EQ(e["error"]["column"], 1);
}

// The exact belief-state fallback through kvp-plan: localize (lost by the knowledge-level
// translation) exits 0 with a validated plan; RockSample8-14 (no move is ever applicable)
// exits 1, "unsolvable", proven by the fallback, not "no-plan-found" (exit 3) as before.
TEST(KvpPlanPddlLimits, ExactFallbackSolvesLocalizeAndProvesRockSample8_14) {
  REQUIRE_CLG_SUITE();
  const CliRun loc = run_plan({clg("localize7", "d.pddl"), clg("localize7", "p.pddl"), "--format",
                               "json", "--time-limit", "60"});
  ASSERT_EQ(loc.exit_code, 0) << loc.out;
  const auto l = nlohmann::json::parse(loc.out);
  EXPECT_EQ(l["status"], "solved");
  EXPECT_EQ(l["details"]["validation"]["valid"], true);
  EXPECT_EQ(l["details"]["validation"]["exhaustive"], true);
  EXPECT_FALSE(l["details"]["incomplete"].empty());  // the translation alone would have lost it

  const CliRun rs = run_plan({clg("RockSample8-14", "d.pddl"), clg("RockSample8-14", "p.pddl"),
                              "--format", "json", "--time-limit", "60"});
  EXPECT_EQ(rs.exit_code, 1) << rs.out;
  const auto r = nlohmann::json::parse(rs.out);
  EXPECT_EQ(r["status"], "unsolvable");
  EXPECT_NE(r["reason"].get<std::string>().find("exact belief-state search"), std::string::npos)
      << r["reason"];
}

}  // namespace
