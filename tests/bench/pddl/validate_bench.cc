// Validator throughput: for the suite's ebtcs instances and for generated bomb-in-package
// problems of growing size, builds the sense-then-dunk plan tree and times its validation
// on every initial state. Usage: kvp_pddl_validate_bench [suite_dir]
#include <fmt/core.h>

#include <chrono>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/validator.h"

namespace {

using kvp::pddl::PlanTree;

// sense p0 -> dunk p0 | sense p1 -> ... -> dunk p(n-1), after flushing the toilet.
PlanTree bomb_plan(int n, const std::string& bomb, const std::string& toilet) {
  PlanTree plan;
  plan.root = -1;
  const int goal = plan.add_goal();
  int next = plan.add_action("dunk", {"p" + std::to_string(n - 1), bomb, toilet}, goal);
  for (int i = n - 2; i >= 0; --i) {
    const std::string p = "p" + std::to_string(i);
    const int dunk = plan.add_action("dunk", {p, bomb, toilet}, goal);
    next = plan.add_observe("sensep", {p, bomb}, dunk, next);
  }
  plan.root = plan.add_action("flush", {toilet}, next);
  return plan;
}

std::string bomb_problem(int n) {
  std::string objects, unknown, oneof;
  for (int i = 0; i < n; ++i) {
    const std::string p = "p" + std::to_string(i);
    objects += " " + p;
    unknown += " (unknown (in " + p + " b0))";
    oneof += " (in " + p + " b0)";
  }
  return "(define (problem gen) (:domain btcs) (:objects b0 - bomb" + objects +
         " - package t0 - toilet) (:init" + unknown + " (oneof" + oneof +
         ")) (:goal (defused b0)))";
}

void row(const std::string& name, const kvp::pddl::PddlInput& input, int n) {
  auto t0 = std::chrono::steady_clock::now();
  auto task = kvp::pddl::ground(input);
  const double ground_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!task) {
    fmt::print("| {} | grounding failed: {} |\n", name, task.error().to_string());
    return;
  }
  const PlanTree plan = bomb_plan(n, "b0", "t0");
  t0 = std::chrono::steady_clock::now();
  auto r = kvp::pddl::validate(*task, plan);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!r) {
    fmt::print("| {} | error: {} |\n", name, r.error().to_string());
    return;
  }
  fmt::print("| {} | {} | {} | {} | {:.1f} | {:.2f} | {} |\n", name, plan.nodes.size(),
             r->states_checked, r->exhaustive ? "yes" : "no", ground_ms, ms,
             r->valid ? "valid" : "INVALID");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(KVP_SHARED_DATA) + "/contingent-clg";
  fmt::print(
      "| instance | plan nodes | states | exhaustive | ground ms | validate ms | result |\n"
      "|---|---|---|---|---|---|---|\n");
  for (int n : {10, 30, 50, 70}) {
    const std::string base = fmt::format("{}/ebtcs/ebtcs-{}", dir, n);
    auto input = kvp::pddl::load_pddl(base + "/d.pddl", base + "/p.pddl");
    if (!input) {
      fmt::print("| ebtcs-{} | {} |\n", n, input.error().to_string());
      continue;
    }
    row(fmt::format("ebtcs-{}", n), *input, n);
  }
  auto domain = kvp::pddl::read_text_file(dir + "/ebtcs/ebtcs-10/d.pddl");
  if (!domain) return 1;
  for (int n : {200, 500, 1000, 2000}) {
    auto input = kvp::pddl::load_pddl_text(*domain, "d.pddl", bomb_problem(n), "gen.pddl");
    if (!input) {
      fmt::print("| generated-{} | {} |\n", n, input.error().to_string());
      continue;
    }
    row(fmt::format("generated-{}", n), *input, n);
  }
  return 0;
}
