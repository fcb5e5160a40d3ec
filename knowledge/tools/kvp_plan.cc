// kvp-plan DOMAIN PROBLEM [--format text|json|dot] [--time-limit SECONDS] [--stats]
// Plans with the symbolic oracle of the problem's `oracle:` section (externs hold unless a
// rule says otherwise). Exit status: 0 solved, 1 no plan (unsolvable or limit), 2 bad input.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>

#include "knowledge/compile.h"
#include "knowledge/planner.h"
#include "knowledge/validator.h"

namespace {

std::string stats_json(const kvp::knowledge::PlannerStats& s) {
  return fmt::format(
      "{{\"search_time_s\": {:.6f}, \"expanded\": {}, \"generated\": {}, \"evaluated\": {}, "
      "\"plan_steps\": {}, \"branch_points\": {}, \"tree_steps\": {:.0f}, \"tree_leaves\": "
      "{:.0f}, \"goal_tiers\": {}, \"searches\": {}, \"reused\": {}, \"extern_calls\": {}, "
      "\"extern_cache_hits\": {}, \"peak_memory_bytes\": {}}}",
      s.search_time_s, s.expanded, s.generated, s.evaluated, s.plan_steps, s.branch_points,
      s.tree_steps, s.tree_leaves, s.goal_tiers, s.searches, s.reused, s.extern_calls,
      s.extern_cache_hits, s.peak_memory_bytes);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace kvp::knowledge;
  CLI::App app{"kvp-plan: knowledge-level contingent planner (PKS semantics)"};
  std::string domain, problem, format = "text";
  double time_limit = 60;
  bool stats = false, validate_plan = false;
  app.add_option("DOMAIN", domain, "domain file")->required();
  app.add_option("PROBLEM", problem, "problem file")->required();
  app.add_option("--format", format, "output format")
      ->check(CLI::IsMember({"text", "json", "dot"}));
  app.add_option("--time-limit", time_limit, "time limit in seconds")->check(CLI::PositiveNumber);
  app.add_flag("--stats", stats, "print search statistics (text: on stderr)");
  app.add_flag("--validate", validate_plan, "validate the plan over all branches");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  auto compiled = compile_files(domain, problem);
  if (!compiled) {
    std::fprintf(stderr, "%s\n", compiled.error().to_string().c_str());
    if (format == "json")
      fmt::print("{{\"status\": \"invalid_input\", \"error\": {}}}\n",
                 json_quote(compiled.error().to_string()));
    return 2;
  }
  SymbolicOracle oracle(compiled->oracle);
  PlannerOptions opt;
  opt.time_limit_s = time_limit;
  PlanResult r = plan(compiled->task, oracle, opt);
  std::string validation;
  if (validate_plan && r.status == PlanStatus::kSolved) {
    SymbolicOracle check_oracle(compiled->oracle);
    ValidationResult v = validate(compiled->task, r.plan, check_oracle);
    validation = v.ok ? "valid" : "INVALID: " + v.message;
  }
  const Task& task = compiled->task;
  if (format == "json") {
    fmt::print("{{\"status\": \"{}\"", to_string(r.status));
    if (!r.reason.empty()) fmt::print(", \"reason\": {}", json_quote(r.reason));
    fmt::print(", \"plan\": {}", r.status == PlanStatus::kSolved ? to_json(task, r.plan) : "null");
    if (!validation.empty()) fmt::print(", \"validation\": {}", json_quote(validation));
    fmt::print(", \"stats\": {}}}\n", stats_json(r.stats));
  } else {
    if (r.status == PlanStatus::kSolved) {
      fmt::print("{}", format == "dot" ? to_dot(task, r.plan) : to_text(task, r.plan));
    } else {
      std::fprintf(stderr, "%s: %s\n", std::string(to_string(r.status)).c_str(), r.reason.c_str());
    }
    if (!validation.empty()) std::fprintf(stderr, "validation: %s\n", validation.c_str());
    if (stats) {
      const auto& s = r.stats;
      std::fprintf(stderr,
                   "status %s, search %.3f s, expanded %ld, generated %ld, evaluated %ld, "
                   "plan steps %ld, branch points %ld, unfolded tree %.0f steps / %.0f leaves, "
                   "goal tiers %d, ground actions %zu, peak memory %zu bytes\n",
                   std::string(to_string(r.status)).c_str(), s.search_time_s, s.expanded,
                   s.generated, s.evaluated, s.plan_steps, s.branch_points, s.tree_steps,
                   s.tree_leaves, s.goal_tiers, task.actions().size(), s.peak_memory_bytes);
    }
  }
  if (r.status == PlanStatus::kSolved) return validation.rfind("INVALID", 0) == 0 ? 1 : 0;
  return r.status == PlanStatus::kInvalidInput ? 2 : 1;
}
