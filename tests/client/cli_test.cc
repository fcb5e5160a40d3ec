// Tests of the `kvp` command line against the FAKE server (fake_server.cc, standing in for
// server/ in these tests only) in a separate process: the commands run in-process through
// run_app (to read their output and errors) and as real `kvp` processes (exit codes, a monitor
// on a request another `kvp` process started). Domain ids 71..79.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "client/cli/app.h"
#include "client/cli/common.h"
#include "client/render.h"
#include "fake.h"
#include "schema_check.h"

using namespace kvp;
using namespace kvp::client;
using namespace kvp::client::testing;

namespace {

enum Domain : uint32_t {
  kPlan = 71,
  kInvalid = 72,
  kNoServer = 73,
  kExecute = 74,
  kCancel = 75,
  kMonitor = 76,
  kStatusExport = 77,
  kBinary = 78,
  kBinaryNoServer = 79,
  kUnknownId = 82,
  kNothingRunning = 83,
  kSchema = 84,
  kWorld = 85,
  kUserTerms = 86,
};

struct Ran {
  int rc = -1;
  std::string out, err;
};

// Runs `kvp --domain-id D args...` in this process.
Ran kvp_cli(uint32_t domain, std::vector<std::string> args) {
  args.insert(args.begin(), {"kvp", "--domain-id", std::to_string(domain)});
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  Ran r;
  r.rc = cli::run_app(static_cast<int>(argv.size()), argv.data(), out, err, false);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::optional<kvp::test::ChildProcess> kvp_process(uint32_t domain,
                                                   const std::vector<std::string>& args) {
  std::vector<std::string> argv = {KVP_CLI, "--domain-id", std::to_string(domain)};
  argv.insert(argv.end(), args.begin(), args.end());
  return kvp::test::ChildProcess::spawn(argv);
}

// Reads the child's stdout to its end and reaps it: the exit code and the output.
std::pair<std::optional<int>, std::string> finish(kvp::test::ChildProcess& child,
                                                  std::chrono::milliseconds timeout) {
  (void)child.wait_for_line("\x01 never printed", timeout);
  return {child.wait(5s), child.output()};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("kvp-client-test-" + std::to_string(getpid()) + "-" + name))
      .string();
}

}  // namespace

TEST(Cli, PlanPrintsTheTreeAndExitsZero) {
  auto server = start_fake_server(kPlan);
  ASSERT_TRUE(server);
  auto r = kvp_cli(kPlan, {"plan", "-d", "mobile-manipulation", "-g", "(poured cup1 bowl)"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "[r1:101] sense-spillable robot1 cup1")) << r.out;
  EXPECT_TRUE(contains(r.out, "[r1:102] branch on spillable(cup1)")) << r.out;
  EXPECT_TRUE(contains(r.out, "result: succeeded")) << r.out;

  // A machine-readable plan on stdout is all that is there.
  r = kvp_cli(kPlan, {"plan", "-d", "mm", "-g", "(x)", "--format", "json"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  auto parsed = plan_from_json(nlohmann::json::parse(r.out, nullptr, false));
  ASSERT_TRUE(parsed) << r.out;
  EXPECT_EQ(parsed->nodes.size(), 7u);
  EXPECT_TRUE(contains(r.err, "result: succeeded")) << r.err;

  const auto file = temp_path("plan.dot");
  r = kvp_cli(kPlan, {"plan", "-d", "mm", "-g", "(x)", "--format", "dot", "-o", file});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  const auto dot = read_file(file);
  std::remove(file.c_str());
  EXPECT_TRUE(dot.starts_with("digraph plan {")) << dot;
  EXPECT_TRUE(contains(dot,
                       "2 [id=\"r1-s102\", class=\"kvp-node kvp-branch\", label=\"r1:102  "
                       "spillable(cup1)?\", shape=diamond"))
      << dot;
}

TEST(Cli, InvalidRequestExitsFailedWithTheReason) {
  auto server = start_fake_server(kInvalid);
  ASSERT_TRUE(server);
  auto r = kvp_cli(kInvalid, {"plan", "-d", "bad", "-g", "(x)"});
  EXPECT_EQ(r.rc, cli::kExitFailed);
  EXPECT_TRUE(contains(r.err, "unknown domain 'bad'")) << r.err;
  EXPECT_TRUE(contains(r.out, "invalid")) << r.out;
}

TEST(Cli, NoServerExitsWithATimeOut) {
  const auto start = std::chrono::steady_clock::now();
  auto r = kvp_cli(kNoServer, {"--timeout", "0.5", "execute", "-d", "mm", "-g", "(x)"});
  EXPECT_EQ(r.rc, cli::kExitTimeout);
  EXPECT_TRUE(contains(r.err, "no answer")) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);

  r = kvp_cli(kNoServer, {"--timeout", "0.3", "status"});
  EXPECT_EQ(r.rc, cli::kExitTimeout);
  EXPECT_TRUE(contains(r.err, "no server")) << r.err;
  r = kvp_cli(kNoServer, {"--timeout", "0.3", "export", "x/1"});
  EXPECT_EQ(r.rc, cli::kExitTimeout) << r.err;
  r = kvp_cli(kNoServer, {"--timeout", "0.3", "monitor"});
  EXPECT_EQ(r.rc, cli::kExitTimeout) << r.err;
  r = kvp_cli(kNoServer, {"--timeout", "0.3", "monitor", "x/1", "--once"});
  EXPECT_EQ(r.rc, cli::kExitTimeout) << r.err;
  r = kvp_cli(kNoServer, {"--timeout", "0.3", "cancel", "x/1"});
  EXPECT_EQ(r.rc, cli::kExitTimeout) << r.err;
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(kvp_cli(kNoServer, {}).rc, cli::kExitUsage);
  EXPECT_EQ(kvp_cli(kNoServer, {"plan", "-g", "(x)"}).rc, cli::kExitUsage);  // no domain
  auto r = kvp_cli(kNoServer, {"plan", "-d", "mm"});                         // no goal/problem
  EXPECT_EQ(r.rc, cli::kExitUsage);
  EXPECT_TRUE(contains(r.err, "--problem")) << r.err;
  EXPECT_EQ(kvp_cli(kNoServer, {"plan", "-d", "mm", "-p", "/no/such/file"}).rc, cli::kExitUsage);
  EXPECT_EQ(kvp_cli(kNoServer, {"monitor", "--once", "--frames", "2"}).rc, cli::kExitUsage);
  EXPECT_EQ(kvp_cli(kNoServer, {"export", "x", "--format", "gif"}).rc, cli::kExitUsage);
  EXPECT_EQ(kvp_cli(500, {"status"}).rc, cli::kExitUsage);  // domain id out of range
  r = kvp_cli(kNoServer, {"--help"});
  EXPECT_EQ(r.rc, cli::kExitOk);
  EXPECT_TRUE(contains(r.out, "monitor")) << r.out;
}

TEST(Cli, ExecuteShowsProgressAndExitsByTerminalState) {
  auto server = start_fake_server(kExecute);
  ASSERT_TRUE(server);
  auto r = kvp_cli(kExecute, {"execute", "-d", "mm", "-g", "(poured cup1 bowl)", "-r", "robot1"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "[executing]")) << r.out;
  EXPECT_TRUE(contains(r.out, "running [r1:101] sense-spillable robot1 cup1")) << r.out;
  EXPECT_TRUE(contains(r.out, "branches: [r1:102]=true")) << r.out;
  EXPECT_TRUE(contains(r.out, "[succeeded] revision 1 100%")) << r.out;

  r = kvp_cli(kExecute, {"execute", "-d", "fail-step", "-g", "(x)"});
  EXPECT_EQ(r.rc, cli::kExitFailed);
  EXPECT_TRUE(contains(r.err, "the cup slipped")) << r.err;

  r = kvp_cli(kExecute, {"execute", "-d", "replan", "-g", "(x)"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "replanned: revision 2")) << r.out;
  EXPECT_TRUE(contains(r.out, "[succeeded] revision 2 100%")) << r.out;
  // After the replanning: the branch revision 1 took keeps its revision, the step running is
  // revision 2's (issue 17: step ids of two revisions were mixed).
  // (The label needs revision 2's plan, which travels on another topic: not asserted.)
  EXPECT_TRUE(contains(r.out, "revision 2")) << r.out;
  EXPECT_TRUE(contains(r.out, "running [r2:103]")) << r.out;
  EXPECT_TRUE(contains(r.out, "branches: [r1:102]=true")) << r.out;
  EXPECT_FALSE(contains(r.out, "[r2:102]=")) << r.out;
}

TEST(Cli, CancelARequestOfAnotherProcess) {
  auto server = start_fake_server(kCancel, 300);
  ASSERT_TRUE(server);
  auto exec = kvp_process(kCancel, {"execute", "-d", "mm", "-g", "(x)", "--request-id", "c1"});
  ASSERT_TRUE(exec);
  ASSERT_TRUE(exec->wait_for_line("[executing]", 20s)) << exec->output();
  auto r = kvp_cli(kCancel, {"cancel", "c1", "--reason", "operator"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "request c1 canceled")) << r.out;
  auto [rc, out] = finish(*exec, 20s);
  EXPECT_EQ(rc, cli::kExitCanceled) << out;
  EXPECT_TRUE(contains(out, "result: canceled: operator")) << out;

  // The server is there but knows nothing of this id.
  r = kvp_cli(kCancel, {"--timeout", "0.5", "cancel", "nobody/7"});
  EXPECT_EQ(r.rc, cli::kExitNotFound) << r.err;
}

TEST(Cli, MonitorShowsARunningRequestOfAnotherProcess) {
  auto server = start_fake_server(kMonitor, 400);
  ASSERT_TRUE(server);
  auto exec = kvp_process(kMonitor, {"execute", "-d", "mm", "-g", "(x)", "--request-id", "m1"});
  ASSERT_TRUE(exec);
  ASSERT_TRUE(exec->wait_for_line("[executing]", 20s)) << exec->output();

  auto mon = kvp_process(kMonitor, {"monitor", "m1", "--frames", "2"});
  ASSERT_TRUE(mon);
  auto [rc, out] = finish(*mon, 20s);
  EXPECT_EQ(rc, cli::kExitOk) << out;
  EXPECT_TRUE(contains(out, "--- kvp monitor, frame 1 ---")) << out;
  EXPECT_TRUE(contains(out, "--- kvp monitor, frame 2 ---")) << out;
  EXPECT_FALSE(contains(out, "frame 3")) << out;
  EXPECT_TRUE(contains(out, "request m1   executing   revision 1")) << out;
  EXPECT_TRUE(contains(out, "[r1:102] branch on spillable(cup1)")) << out;
  EXPECT_TRUE(contains(out, "<== current")) << out;
  EXPECT_FALSE(contains(out, "\x1b[")) << "no ANSI codes when stdout is not a terminal";

  // Without an id: the running request; --once prints one complete frame.
  auto once = kvp_cli(kMonitor, {"monitor", "--once"});
  EXPECT_EQ(once.rc, cli::kExitOk) << once.err;
  EXPECT_TRUE(contains(once.out, "request m1")) << once.out;
  EXPECT_TRUE(contains(once.out, "frame 1")) << once.out;
  EXPECT_FALSE(contains(once.out, "frame 2")) << once.out;

  // Until the end: the last frame shows the branch taken and the terminal state.
  auto full = kvp_cli(kMonitor, {"monitor", "m1"});
  EXPECT_EQ(full.rc, cli::kExitOk) << full.err;
  const auto last = full.out.substr(full.out.rfind("--- kvp monitor"));
  EXPECT_TRUE(contains(last, "succeeded")) << last;
  EXPECT_TRUE(contains(last, "true: (taken)")) << last;
  EXPECT_TRUE(contains(last, "[-]     [r1:105] pour robot1 cup1 bowl")) << last;
  auto [exec_rc, exec_out] = finish(*exec, 20s);
  EXPECT_EQ(exec_rc, cli::kExitOk) << exec_out;
}

TEST(Cli, StatusAndExportOfAFinishedRequest) {
  auto server = start_fake_server(kStatusExport);
  ASSERT_TRUE(server);
  ASSERT_EQ(kvp_cli(kStatusExport, {"plan", "-d", "mm", "-g", "(x)", "--request-id", "e1"}).rc,
            cli::kExitOk);

  auto r = kvp_cli(kStatusExport, {"status"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "e1")) << r.out;
  EXPECT_TRUE(contains(r.out, "succeeded")) << r.out;
  r = kvp_cli(kStatusExport, {"status", "e1"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "state:    succeeded")) << r.out;
  r = kvp_cli(kStatusExport, {"--timeout", "0.5", "status", "nobody/1"});
  EXPECT_EQ(r.rc, cli::kExitNotFound) << r.err;

  r = kvp_cli(kStatusExport, {"export", "e1", "--format", "json"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  auto plan = plan_from_json(nlohmann::json::parse(r.out));
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->request_id, "e1");
  EXPECT_EQ(plan->nodes.size(), 7u);
  r = kvp_cli(kStatusExport, {"export", "e1", "--format", "dot"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  // A plan-only request executed nothing: its graph is the plan's, with nothing marked.
  EXPECT_EQ(r.out, render_dot(*plan));
  EXPECT_FALSE(contains(r.out, "kvp-executed")) << r.out;

  const auto svg = temp_path("e1.svg");
  r = kvp_cli(kStatusExport, {"export", "e1", "--format", "svg", "--executed", "-o", svg});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(read_file(svg), "<svg"));
  EXPECT_TRUE(contains(read_file(svg), "r1&#45;s102")) << "step ids reach the SVG";
  std::remove(svg.c_str());
  r = kvp_cli(kStatusExport, {"export", "e1", "--format", "png"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(r.out.starts_with("\x89PNG")) << r.out.substr(0, 16);
  r = kvp_cli(kStatusExport, {"export", "e1", "--format", "gif"});
  EXPECT_NE(r.rc, cli::kExitOk);
  r = kvp_cli(kStatusExport, {"--timeout", "0.5", "export", "nobody/1"});
  EXPECT_EQ(r.rc, cli::kExitNotFound) << r.err;
}

// An unknown id is answered once the server's history has arrived, not after --timeout (here
// 30 s; the bound is generous for a loaded machine, the figure is in tests/bench/README.md).
TEST(Cli, AnUnknownIdIsReportedSoonAfterTheServerIsFound) {
  auto server = start_fake_server(kUnknownId);
  ASSERT_TRUE(server);
  ASSERT_EQ(kvp_cli(kUnknownId, {"plan", "-d", "mm", "-g", "(x)", "--request-id", "u1"}).rc,
            cli::kExitOk);
  for (const std::vector<std::string>& command : {std::vector<std::string>{"status", "nobody/1"},
                                                  {"cancel", "nobody/1"},
                                                  {"export", "nobody/1"},
                                                  {"monitor", "nobody/1"},
                                                  {"monitor", "nobody/1", "--once"}}) {
    SCOPED_TRACE(command.front());
    std::vector<std::string> args = {"--timeout", "30"};
    args.insert(args.end(), command.begin(), command.end());
    const auto start = std::chrono::steady_clock::now();
    const auto r = kvp_cli(kUnknownId, args);
    const auto took = std::chrono::steady_clock::now() - start;
    EXPECT_EQ(r.rc, cli::kExitNotFound) << r.err;
    EXPECT_TRUE(contains(r.err, "knows no request nobody/1")) << r.err;
    EXPECT_LT(took, 5s);
  }
  // The known one is still found (its history arrives within the settling time).
  auto r = kvp_cli(kUnknownId, {"--timeout", "30", "status", "u1"});
  EXPECT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "state:    succeeded")) << r.out;
}

TEST(Cli, MonitorWithNothingRunningSaysSo) {
  auto server = start_fake_server(kNothingRunning);
  ASSERT_TRUE(server);
  ASSERT_EQ(kvp_cli(kNothingRunning, {"plan", "-d", "mm", "-g", "(x)", "--request-id", "done1"}).rc,
            cli::kExitOk);
  const auto start = std::chrono::steady_clock::now();
  const auto r = kvp_cli(kNothingRunning, {"--timeout", "30", "monitor"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_EQ(r.rc, cli::kExitNotFound) << r.err;
  EXPECT_TRUE(contains(r.err, "no request is running on domain 83")) << r.err;
  EXPECT_TRUE(contains(r.err, "done1")) << "names the latest: " << r.err;
  EXPECT_FALSE(contains(r.out, "kvp monitor, frame")) << "shows no old request: " << r.out;
}

TEST(Cli, ExitCodesOfTheBinary) {
  auto server = start_fake_server(kBinary);
  ASSERT_TRUE(server);
  auto ok = kvp_process(kBinary, {"execute", "-d", "mm", "-g", "(x)"});
  auto bad = kvp_process(kBinary, {"plan", "-d", "bad", "-g", "(x)"});
  auto none = kvp_process(kBinaryNoServer, {"--timeout", "0.5", "plan", "-d", "mm", "-g", "(x)"});
  auto usage = kvp_process(kBinary, {"frobnicate"});
  ASSERT_TRUE(ok && bad && none && usage);
  EXPECT_EQ(finish(*ok, 20s).first, cli::kExitOk);
  EXPECT_EQ(finish(*bad, 20s).first, cli::kExitFailed);
  EXPECT_EQ(finish(*none, 20s).first, cli::kExitTimeout);
  EXPECT_EQ(finish(*usage, 20s).first, cli::kExitUsage);
}

// Issue 17, item 2: every JSON the CLI writes (kvp plan, kvp execute, kvp export, kvp status
// ID) is a kvp-plan-1 document (idl/schema/kvp-plan-1.schema.json, python3-jsonschema), and an
// executed request's export and status carry the executed steps with robot, role, times and
// outcome, each named with its revision.
TEST(Cli, EveryJsonOutputIsAPlanSchemaDocument) {
  auto server = start_fake_server(kSchema);
  ASSERT_TRUE(server);
  std::vector<std::string> docs;
  auto r =
      kvp_cli(kSchema, {"plan", "-d", "mm", "-g", "(x)", "--format", "json", "--request-id", "s1"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  docs.push_back(r.out);
  r = kvp_cli(kSchema,
              {"execute", "-d", "replan", "-g", "(x)", "--format", "json", "--request-id", "s2"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  // One document per revision seen (revision 1 may be overtaken by 2 on a loaded machine).
  const auto second = r.out.find("\n}\n{");
  if (second == std::string::npos) {
    docs.push_back(r.out);
  } else {
    docs.push_back(r.out.substr(0, second + 3));
    docs.push_back(r.out.substr(second + 3));
  }
  for (const auto& id : {"s1", "s2"}) {
    r = kvp_cli(kSchema, {"export", id, "--format", "json"});
    ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
    docs.push_back(r.out);
    r = kvp_cli(kSchema, {"status", id, "--format", "json"});
    ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
    docs.push_back(r.out);
  }
  const auto v = kvp::test::validate_plan_documents(docs);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_TRUE(contains(v.output, fmt::format("{} documents, 0 errors", docs.size()))) << v.output;

  // The executed request's status: revision 2's plan, revision 1's branch and steps by name.
  const auto status = nlohmann::json::parse(docs.back());
  EXPECT_EQ(status["producer"], "kvp status");
  EXPECT_EQ(status["revision"], 2);
  const auto& ex = status["execution"];
  EXPECT_EQ(ex["state"], "succeeded");
  ASSERT_EQ(ex["branches"].size(), 1u);
  EXPECT_EQ(ex["branches"][0]["ref"], "r1:102");
  ASSERT_GE(ex["executed"].size(), 2u);
  const auto& sense = ex["executed"][1];
  EXPECT_EQ(sense["ref"], "r1:101");
  EXPECT_EQ(sense["action"], "sense-spillable");
  EXPECT_EQ(sense["robot_id"], "robot1");
  EXPECT_EQ(sense["role"], "force_sensor");
  EXPECT_EQ(sense["outcome"]["flag"], true);
  EXPECT_LT(sense["start"]["sec"].get<int64_t>(), sense["end"]["sec"].get<int64_t>());

  // ... and as text: every step named with its revision.
  r = kvp_cli(kSchema, {"status", "s2"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "branch:   [r1:102] -> true")) << r.out;
  EXPECT_TRUE(contains(r.out,
                       "executed: [r1:101] sense-spillable robot1 cup1  "
                       "(robot1/force_sensor)  done in 1.00 s -> true"))
      << r.out;
}

// Issue 17, item 1: the plan lists the facts the world replaced, the CLI prints them, and
// --no-world asks for a plan from the problem alone.
TEST(Cli, PlanPrintsTheFactsTheWorldReplacedAndNoWorldAsksForNone) {
  auto server = start_fake_server(kWorld);
  ASSERT_TRUE(server);
  auto r = kvp_cli(kWorld, {"plan", "-d", "world", "-g", "(x)"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_TRUE(contains(r.out, "the world state replaced 1 fact of the problem")) << r.out;
  EXPECT_TRUE(contains(r.out, "  on(c2, ?): problem source, world target")) << r.out;
  r = kvp_cli(kWorld, {"plan", "-d", "world", "-g", "(x)", "--format", "json"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["world_overrides"].size(), 1u);
  EXPECT_EQ(j["world_overrides"][0]["world_value"], "target");
  EXPECT_TRUE(contains(r.err, "on(c2, ?): problem source, world target")) << r.err;
  r = kvp_cli(kWorld, {"plan", "-d", "world", "-g", "(x)", "--no-world"});
  ASSERT_EQ(r.rc, cli::kExitOk) << r.err;
  EXPECT_FALSE(contains(r.out, "world state replaced")) << r.out;
}

// Issue 17, item 4: a position the server names in the problem it was sent ("request:ID:L:C")
// is shown in the file the CLI sent ("my.kvp:L:C").
TEST(Cli, ProblemErrorsNameTheFileTheCliSent) {
  auto server = start_fake_server(kUserTerms);
  ASSERT_TRUE(server);
  const auto file = temp_path("my.kvp");
  std::ofstream(file) << "problem p for force_sensing\n";
  auto r = kvp_cli(kUserTerms, {"plan", "-d", "bad-problem", "-p", file, "--request-id", "u1"});
  std::remove(file.c_str());
  EXPECT_EQ(r.rc, cli::kExitFailed);
  EXPECT_TRUE(contains(r.err, file + ":11:12: error: unknown object 'c9'")) << r.err;
  EXPECT_TRUE(contains(r.out, file + ":11:12")) << r.out;
  EXPECT_FALSE(contains(r.out + r.err, "request:u1:")) << r.out << r.err;
}
