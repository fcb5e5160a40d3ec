// The seed paper's Table 1: the stacking task, n = 1..12 blocks, planned with the geometric
// oracle (server/core/geometric_oracle.h). Prints one row per n: total, symbolic planning, IK
// and path planning time and calls, median and 90th percentile per call, collision checks.
//
// With no options the oracle's and the layout's defaults (the default world, arm motions planned
// and swept-checked); the options below only vary them:
//   kvp_table1_bench [--min 1] [--max 12] [--time-limit 300] [--table-top 0.10] [--ik-seeds 4]
//   [--standoff 0.5] [--table-depth 0.4] [--no-plan-motions] [--validate] [--shortcut-window W]
//   [--earliest-goal-tiers]
//                    [--only isVisible|isReachableLocation|isFreeVolume]  (diagnosis)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <ompl/util/Console.h>

#include "knowledge/compile.h"
#include "knowledge/parser.h"
#include "knowledge/planner.h"
#include "knowledge/validator.h"
#include "server/core/geometric_oracle.h"
#include "server/core/geometric_world.h"

namespace k = kvp::knowledge;
namespace c = kvp::server::core;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

// Diagnosis: answers one extern kind geometrically, the others true.
class OnlyOracle : public k::ExternOracle {
 public:
  OnlyOracle(k::ExternOracle& inner, std::string name) : inner_(inner), name_(std::move(name)) {}
  std::optional<k::StateFootprint> footprint(const k::Task& task,
                                             k::ExternAtomId e) const override {
    return inner_.footprint(task, e);
  }
  k::ExternResult evaluate(const k::Task& task, k::ExternAtomId e,
                           const k::KnowledgeState& s) override {
    if (task.extern_atoms()[e].name != name_) return {true, ""};
    auto r = inner_.evaluate(task, e, s);
    if (!r.value)
      std::printf("    false: %s: %s\n", task.extern_name(e).c_str(), r.payload.c_str());
    return r;
  }

 private:
  k::ExternOracle& inner_;
  std::string name_;
};

}  // namespace

int main(int argc, char** argv) {
  int min_n = 1, max_n = 12;
  double time_limit = 300;
  bool validate = false;
  bool macros = true;     // --no-macros: the planner without plateau-escaping macros (before)
  bool role_ties = true;  // --no-role-ties: ties by ids only (before issue 15's fourth pass)
  bool structural = k::PlannerOptions{}.structural_ties;      // --structural-ties / --id-ties
  int shortcut_window = k::PlannerOptions{}.shortcut_window;  // --shortcut-window W (0: off)
  bool latest_tiers = k::PlannerOptions{}.latest_goal_tiers;  // --earliest-goal-tiers: off
  std::string only;  // diagnosis: geometry for this extern only
  c::WorldLayoutOptions layout;
  c::GeometricOracleOptions oracle_options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--min" && i + 1 < argc) {
      min_n = std::atoi(argv[++i]);
    } else if (a == "--max" && i + 1 < argc) {
      max_n = std::atoi(argv[++i]);
    } else if (a == "--time-limit" && i + 1 < argc) {
      time_limit = std::atof(argv[++i]);
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--table-top" && i + 1 < argc) {
      layout.table_top = std::atof(argv[++i]);
    } else if (a == "--ik-seeds" && i + 1 < argc) {
      oracle_options.ik_seeds = std::atoi(argv[++i]);
    } else if (a == "--table-depth" && i + 1 < argc) {
      layout.table_depth = std::atof(argv[++i]);
    } else if (a == "--standoff" && i + 1 < argc) {
      oracle_options.standoff = std::atof(argv[++i]);
    } else if (a == "--plan-motions") {
      oracle_options.plan_motions = true;  // the default; kept for old command lines
    } else if (a == "--no-plan-motions") {
      oracle_options.plan_motions = false;
    } else if (a == "--validate") {
      validate = true;
    } else if (a == "--no-macros") {
      macros = false;
    } else if (a == "--no-role-ties") {
      role_ties = false;
    } else if (a == "--structural-ties") {
      structural = true;
    } else if (a == "--id-ties") {
      structural = false;
    } else if (a == "--shortcut-window" && i + 1 < argc) {
      shortcut_window = std::atoi(argv[++i]);
    } else if (a == "--earliest-goal-tiers") {
      latest_tiers = false;
    } else {
      std::fprintf(stderr,
                   "usage: kvp_table1_bench [--min N] [--max N] [--time-limit S] [--validate] "
                   "[--no-macros] [--no-role-ties] [--structural-ties | --id-ties] "
                   "[--shortcut-window W] [--earliest-goal-tiers]\n");
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string deploy = KVP_DEPLOY_DIR;
  const auto t_robot = Clock::now();
  auto robot = c::GeometricRobot::load(deploy + "/models/katana_robotino.urdf");
  if (!robot) {
    std::fprintf(stderr, "robot: %s\n", robot.error().c_str());
    return 1;
  }
  std::printf("robot model loaded once in %.1f ms (not in the rows)\n", 1e3 * since(t_robot));
  auto dtext = k::read_text_file(deploy + "/domains/mobile_manipulation.kvp");
  if (!dtext) return 1;
  auto domain = k::parse_domain(*dtext, "mobile_manipulation.kvp");
  if (!domain) {
    std::fprintf(stderr, "%s\n", domain.error().to_string().c_str());
    return 1;
  }
  std::printf("%3s %-8s %5s | %8s %8s | %8s %6s %7s %7s | %7s %5s %7s %7s | %8s %6s %5s %s\n", "n",
              "status", "steps", "total_s", "symb_s", "ik_s", "ik_n", "ik_med", "ik_p90", "path_s",
              "path_n", "p_med", "p_p90", "coll_chk", "evals", "hits", validate ? "valid" : "");
  int failures = 0;
  for (int n = min_n; n <= max_n; ++n) {
    const std::string file = fmt::format("{}/domains/problems/stacking-{:02d}.kvp", deploy, n);
    const auto t0 = Clock::now();
    auto ptext = k::read_text_file(file);
    if (!ptext) return 1;
    auto problem = k::parse_problem(*ptext, file);
    if (!problem) return 1;
    auto compiled = k::compile(*domain, *problem);
    if (!compiled) {
      std::fprintf(stderr, "%s\n", compiled.error().to_string().c_str());
      return 1;
    }
    auto world = c::StackingWorld::create(compiled->task, *problem, layout);
    if (!world) {
      std::fprintf(stderr, "%s\n", world.error().c_str());
      return 1;
    }
    c::GeometricOracle oracle(*robot, *world, oracle_options);
    k::PlannerOptions options;
    options.time_limit_s = time_limit;
    options.macros = macros;
    options.goal_role_ties = role_ties;
    options.structural_ties = structural;
    options.shortcut_window = shortcut_window;
    options.latest_goal_tiers = latest_tiers;
    OnlyOracle only_oracle(oracle, only);
    auto result = only.empty() ? k::plan(compiled->task, oracle, options)
                               : k::plan(compiled->task, only_oracle, options);
    const double total = since(t0);
    const auto& st = oracle.stats();
    const double symbolic = total - st.total_time;
    std::string valid;
    if (validate && result.status == k::PlanStatus::kSolved) {
      c::GeometricOracle check(*robot, *world, oracle_options);
      valid = k::validate(compiled->task, result.plan, check).ok ? "yes" : "NO";
      if (valid == "NO") ++failures;
    }
    if (result.status != k::PlanStatus::kSolved) {
      ++failures;
      // Which locations the robot cannot reach, in the initial state (a diagnosis).
      c::GeometricOracle probe(*robot, *world, oracle_options);
      const auto& task = compiled->task;
      for (k::ExternAtomId e = 0; e < static_cast<k::ExternAtomId>(task.extern_atoms().size());
           ++e) {
        if (task.extern_atoms()[e].name != "isReachableLocation") continue;
        if (!probe.evaluate(task, e, task.initial_state()).value) {
          std::printf("    unreachable: %s\n", task.extern_name(e).c_str());
        }
      }
    }
    std::printf(
        "%3d %-8s %5.0f | %8.3f %8.3f | %8.4f %6ld %7.3f %7.3f | %7.4f %5ld %7.3f %7.3f | %8ld "
        "%6ld %5ld %s\n",
        n, std::string(k::to_string(result.status)).c_str(), result.stats.tree_steps, total,
        symbolic, st.ik_time(), st.ik_calls, 1e3 * quantile(st.ik_times, 0.5),
        1e3 * quantile(st.ik_times, 0.9), st.path_time(), st.path_calls,
        1e3 * quantile(st.path_times, 0.5), 1e3 * quantile(st.path_times, 0.9), st.collision_checks,
        st.evaluations, result.stats.extern_cache_hits, valid.c_str());
    std::printf("    swept: %ld checks (%ld by clearance), %.3f s; IK cache hits %ld\n",
                st.swept_checks, st.swept_certified, st.swept_time, st.ik_cache_hits);
    std::fflush(stdout);
  }
  std::printf("times in s; ik_med/ik_p90/p_med/p_p90 in ms per call; symb_s = total - oracle\n");
  return failures == 0 ? 0 : 1;
}
