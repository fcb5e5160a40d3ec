// What the execution engine's world check costs (PlanningCore::contradiction, run on the
// server's I/O thread before every step of a domain with world_facts): compile the request's
// problem, replay the executed history, compare with the world. Google Benchmark; table and
// command in tests/bench/README.md, section "server".

#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "server/core/planning_core.h"
#include "server/shell/config.h"

using namespace kvp::server::core;

namespace {

const std::string kDeploy = KVP_DEPLOY_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The deployment's configuration (deploy/server.yaml: its domains, roles and world_facts),
// with world facts for mobile manipulation too, and the symbolic oracle: the check does not
// evaluate externs, and stacking-20 has no plan in the geometric world the server generates.
const PlanningCore& core() {
  static PlanningCore c = [] {
    auto full = kvp::server::load_config(kDeploy + "/server.yaml");
    if (!full) throw std::runtime_error(full.error());
    for (auto& d : full->core.domains) {
      if (d.name == "mobile_manipulation") d.object_at = "getObjectLocation";
      d.oracle = nullptr;
    }
    auto made = PlanningCore::create(full->core);
    if (!made) throw std::runtime_error(made.error());
    return std::move(*made);
  }();
  return c;
}

// The steps along the plan's first branches, with the outcomes that select them.
std::vector<ExecutedStep> first_path(const Plan& plan) {
  std::vector<ExecutedStep> path;
  uint32_t at = 0;
  while (at < plan.nodes.size()) {
    const Node& n = plan.nodes[at];
    if (n.kind == Node::Kind::kGoal || n.edges.empty()) break;
    if (n.kind == Node::Kind::kAction) {
      path.push_back({n.action, n.arguments, {}});
    } else if (!path.empty()) {
      path.back().outcome = n.edges[0].outcome;
    }
    at = n.edges[0].child;
  }
  return path;
}

// A request halfway through its plan; the world shows an object the task does not know, so
// the check does all its work (compile, replay, compare) and finds nothing to correct.
Request halfway(const std::string& domain, const std::string& problem_file) {
  Request r{.request_id = "bench", .domain = domain, .problem = read(problem_file)};
  const Plan plan = core().plan(r);
  if (plan.status != Status::kSolved) throw std::runtime_error(problem_file + ": " + plan.reason);
  auto path = first_path(plan);
  path.resize(path.size() / 2);
  r.history = std::move(path);
  const Plan replanned = core().plan(r);  // the history must replay, or the check measures nothing
  if (replanned.status != Status::kSolved) {
    throw std::runtime_error(problem_file + " halfway: " + replanned.reason);
  }
  r.seen = {{"somebody_elses_cup", {"target"}}};
  return r;
}

void run(benchmark::State& state, const std::string& domain, const std::string& stem) {
  const Request r = halfway(
      domain, fmt::format("{}/domains/problems/{}-{:02}.kvp", kDeploy, stem, state.range(0)));
  for (auto _ : state) {
    auto why = core().contradiction(r);
    if (why) throw std::runtime_error("unexpected contradiction: " + *why);
    benchmark::DoNotOptimize(why);
  }
  state.counters["history_steps"] = static_cast<double>(r.history.size());
}

void WorldCheckForceSensing(benchmark::State& state) { run(state, "force_sensing", "force"); }
void WorldCheckStacking(benchmark::State& state) { run(state, "mobile_manipulation", "stacking"); }

}  // namespace

BENCHMARK(WorldCheckForceSensing)->Arg(3)->Arg(6)->Arg(12)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(WorldCheckStacking)->Arg(3)->Arg(8)->Arg(12)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
