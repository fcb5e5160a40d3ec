// Knowledge-level planner benchmark: the stacking family (MOBILE MANIPULATION, n = 1..30) and
// FORCE SENSING (n = 1..20), with the symbolic oracle. Prints two tables (tests/bench/README.md).
// Usage: kvp_knowledge_bench [--max-stacking N] [--max-force N] [--validate-force-up-to N]
//          [--structural-ties 1] [--latest-goal-tiers 0] [--print-stacking N]
// --structural-ties 1 plans with PlannerOptions::structural_ties, --latest-goal-tiers 0 without
// PlannerOptions::latest_goal_tiers (before issue 15's sixth pass); --print-stacking N prints the
// plan of stacking-N (diagnosis of plan lengths).
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "knowledge/compile.h"
#include "knowledge/planner.h"
#include "knowledge/validator.h"

using namespace kvp::knowledge;

namespace {

int count_named(const Task& task, const PlanTree& plan, const char* name) {
  int n = 0;
  for (const auto& node : plan.nodes())
    if (node.kind == PlanNode::Kind::kStep && task.actions()[node.action].name == name) ++n;
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  int max_stacking = 30, max_force = 20, validate_force = 20, print_stacking = 0;
  PlannerOptions options;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--max-stacking"))
      max_stacking = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--max-force"))
      max_force = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--validate-force-up-to"))
      validate_force = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--structural-ties"))
      options.structural_ties = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--latest-goal-tiers"))
      options.latest_goal_tiers = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--print-stacking"))
      print_stacking = std::atoi(argv[i + 1]);
  }
  const std::string dir = KVP_DOMAINS_DIR;
  int failures = 0;
  fmt::print("MOBILE MANIPULATION stacking (symbolic oracle)\n");
  fmt::print("{:>3} {:>10} {:>8} {:>9} {:>10} {:>6} {:>8} {:>6} {:>11} {:>8} {:>6}\n", "n",
             "search_s", "cpu_s", "expanded", "generated", "steps", "pick-ups", "2n-1", "memory_B",
             "actions", "valid");
  for (int n = 1; n <= max_stacking; ++n) {
    auto c = compile_files(dir + "/mobile_manipulation.kvp",
                           dir + fmt::format("/problems/stacking-{:02d}.kvp", n));
    if (!c) {
      fmt::print("{}\n", c.error().to_string());
      return 2;
    }
    SymbolicOracle oracle(c->oracle);
    std::clock_t c0 = std::clock();
    PlanResult r = plan(c->task, oracle, options);
    double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    bool valid = false;
    int picks = -1;
    if (r.status == PlanStatus::kSolved) {
      SymbolicOracle check(c->oracle);
      valid = validate(c->task, r.plan, check).ok;
      picks = count_named(c->task, r.plan, "pickUp");
    }
    if (!valid || picks != 2 * n - 1) ++failures;
    if (n == print_stacking) fmt::print("{}", to_text(c->task, r.plan));
    fmt::print("{:>3} {:>10.4f} {:>8.4f} {:>9} {:>10} {:>6} {:>8} {:>6} {:>11} {:>8} {:>6}\n", n,
               r.stats.search_time_s, cpu, r.stats.expanded, r.stats.generated, r.stats.plan_steps,
               picks, 2 * n - 1, r.stats.peak_memory_bytes, c->task.actions().size(),
               r.status == PlanStatus::kSolved ? (valid ? "yes" : "NO") : to_string(r.status));
  }
  fmt::print("\nFORCE SENSING (symbolic oracle; tree = unfolded plan tree, DAG = stored)\n");
  fmt::print(
      "{:>3} {:>10} {:>8} {:>9} {:>10} {:>9} {:>9} {:>12} {:>10} {:>11} {:>6} {:>10} {:>8}\n", "n",
      "search_s", "cpu_s", "expanded", "generated", "DAG_steps", "branches", "tree_steps",
      "tree_leaves", "memory_B", "valid", "validate_s", "visits");
  for (int n = 1; n <= max_force; ++n) {
    auto c = compile_files(dir + "/force_sensing.kvp",
                           dir + fmt::format("/problems/force-{:02d}.kvp", n));
    if (!c) {
      fmt::print("{}\n", c.error().to_string());
      return 2;
    }
    SymbolicOracle oracle(c->oracle);
    std::clock_t c0 = std::clock();
    PlanResult r = plan(c->task, oracle, options);
    double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::string valid = r.status == PlanStatus::kSolved ? "-" : std::string(to_string(r.status));
    double validate_s = -1;
    long visits = -1;
    if (r.status == PlanStatus::kSolved && n <= validate_force) {
      SymbolicOracle check(c->oracle);
      auto v0 = std::chrono::steady_clock::now();
      ValidationResult v = validate(c->task, r.plan, check);
      validate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
      visits = v.steps;
      // The validator counts the unfolded tree's leaves itself: they must match the planner's.
      bool ok = v.ok && static_cast<double>(v.paths) == r.stats.tree_leaves;
      valid = ok ? "yes" : "NO";
      if (!ok) ++failures;
    }
    if (r.status != PlanStatus::kSolved) ++failures;
    fmt::print(
        "{:>3} {:>10.4f} {:>8.4f} {:>9} {:>10} {:>9} {:>9} {:>12.0f} {:>10.0f} {:>11} {:>6} "
        "{:>10.4f} {:>8}\n",
        n, r.stats.search_time_s, cpu, r.stats.expanded, r.stats.generated, r.stats.plan_steps,
        r.stats.branch_points, r.stats.tree_steps, r.stats.tree_leaves, r.stats.peak_memory_bytes,
        valid, validate_s, visits);
  }
  return failures == 0 ? 0 : 1;
}
