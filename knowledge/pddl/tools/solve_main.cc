// kvp-pddl-solve: solves a CLG contingent PDDL domain/problem pair with the knowledge-level
// planner and validates the plan (solve.h). Prints a one-line summary, the JSON or the DOT.
// Exit status: 0 solved and validated, 1 any other outcome, 2 bad input or usage.
#include <fmt/core.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "knowledge/pddl/solve.h"

namespace {

constexpr const char* kUsage =
    "usage: kvp-pddl-solve DOMAIN.pddl PROBLEM.pddl [--time-limit S] [--memory-limit MB] "
    "[--json | --dot] [--inference-as-steps] [--ex-falso-in-heuristic] [--no-regress-closure]\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  kvp::pddl::PddlSolveOptions options;
  std::string format = "summary";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--time-limit" && i + 1 < argc) {
      char* end = nullptr;
      options.time_limit_s = std::strtod(argv[++i], &end);
      if (*end != '\0' || options.time_limit_s <= 0) {
        fmt::print(stderr, "bad --time-limit '{}'\n{}", argv[i], kUsage);
        return 2;
      }
    } else if (a == "--memory-limit" && i + 1 < argc) {
      char* end = nullptr;
      const long mb = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || mb < 0) {
        fmt::print(stderr, "bad --memory-limit '{}'\n{}", argv[i], kUsage);
        return 2;
      }
      options.memory_limit_mb = static_cast<std::size_t>(mb);
    } else if (a == "--inference-as-steps") {  // TranslateOptions, for comparisons
      options.translate.inference_as_closure = false;
    } else if (a == "--ex-falso-in-heuristic") {
      options.translate.ex_falso_in_heuristic = true;
    } else if (a == "--no-regress-closure") {  // knowledge::PlannerOptions::regress_closure
      options.regress_closure = false;
    } else if (a == "--json" || a == "--dot") {
      format = a.substr(2);
    } else if (!a.empty() && a[0] == '-') {
      fmt::print(stderr, "unknown option '{}'\n{}", a, kUsage);
      return 2;
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) {
    fmt::print(stderr, "{}", kUsage);
    return 2;
  }
  auto s = kvp::pddl::solve_pddl(files[0], files[1], options);
  if (!s) {
    fmt::print(stderr, "{}\n", s.error().to_string());
    return 2;
  }
  if (format == "json") {
    fmt::print("{}", kvp::pddl::to_json(*s));
  } else if (format == "dot") {
    fmt::print("{}", kvp::pddl::to_dot(*s));
  } else {
    fmt::print("{}: {} in {:.3f} s (plan {:.3f} s); plan nodes {}, branch points {}, depth {}{}\n",
               s->problem_name, kvp::pddl::to_string(s->status), s->times.total_s, s->times.plan_s,
               s->size.nodes, s->size.branch_points, s->size.depth,
               s->reason.empty() ? "" : "\n" + s->reason);
  }
  for (const std::string& n : s->notes) fmt::print(stderr, "note: {}\n", n);
  return s->status == kvp::pddl::PddlStatus::kSolved ? 0 : 1;
}
