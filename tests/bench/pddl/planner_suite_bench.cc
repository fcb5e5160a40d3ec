// The whole CLG suite end to end: load, ground, translate onto the knowledge level, plan with
// the knowledge planner (time limit per instance), read its DOT plan back and validate it with
// the independent PDDL validator. Prints one row per instance and a coverage table per family.
// Usage: kvp_pddl_planner_suite_bench [time_limit_s=10] [suite_dir] [family]
#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "knowledge/extern_oracle.h"
#include "knowledge/pddl/dot_reader.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/pddl/validator.h"
#include "knowledge/plan_tree.h"
#include "knowledge/planner.h"

namespace {

namespace kn = kvp::knowledge;

struct Family {
  int instances = 0;
  int validated = 0;
  std::string largest;
  double largest_s = 0;
  long largest_bytes = -1;
};

std::string first_line(const std::string& s, std::size_t max = 110) {
  std::string l = s.substr(0, s.find('\n'));
  return l.size() > max ? l.substr(0, max) + "..." : l;
}

}  // namespace

int main(int argc, char** argv) {
  const double limit = argc > 1 ? std::atof(argv[1]) : 10.0;
  const std::string dir = argc > 2 ? argv[2] : std::string(KVP_SHARED_DATA) + "/contingent-clg";
  std::ifstream in(dir + "/instances.tsv");
  if (!in) {
    fmt::print(stderr, "cannot read {}/instances.tsv\n", dir);
    return 1;
  }
  std::string line;
  std::getline(in, line);
  const std::string only = argc > 3 ? argv[3] : "";
  std::map<std::string, Family> families;
  fmt::print(
      "| family | instance | status | plan s | steps | branches | depth | states checked |"
      " detail |\n|---|---|---|---|---|---|---|---|---|\n");
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string suite, family, name, dom, prob, bytes_d, bytes_p;
    for (std::string* field : {&suite, &family, &name, &dom, &prob, &bytes_d, &bytes_p}) {
      std::getline(f, *field, '\t');
    }
    // Instance size for "largest solved": the files' bytes (instances.tsv is in name order).
    const long bytes = std::atol(bytes_d.c_str()) + std::atol(bytes_p.c_str());
    if (!only.empty() && family != only) continue;
    Family& fam = families[family];
    ++fam.instances;
    auto row = [&](const std::string& status, const std::string& detail) {
      fmt::print("| {} | {} | {} | - | - | - | - | - | {} |\n", family, name, status,
                 first_line(detail));
    };
    auto input = kvp::pddl::load_pddl(dir + "/" + dom, dir + "/" + prob);
    if (!input) {
      row("rejected (input)", input.error().to_string());
      continue;
    }
    auto task = kvp::pddl::ground(*input);
    if (!task) {
      row("rejected (grounding)", task.error().message);
      continue;
    }
    auto translation = kvp::pddl::to_knowledge_task(*task);
    if (!translation) {
      row("rejected (translation)", translation.error().message);
      continue;
    }
    kn::SymbolicOracle oracle(kn::SymbolicRules{});
    kn::PlannerOptions options;
    options.time_limit_s = limit;
    const auto t0 = std::chrono::steady_clock::now();
    const kn::PlanResult r = kn::plan(translation->task, oracle, options);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.status != kn::PlanStatus::kSolved) {
      std::string detail = r.reason;
      for (const std::string& n : translation->notes) detail += "; " + n;
      fmt::print("| {} | {} | {} | {:.2f} | - | - | - | - | {} |\n", family, name,
                 kn::to_string(r.status), secs, first_line(detail, 160));
      continue;
    }
    auto plan = kvp::pddl::read_dot_plan(kn::to_dot(translation->task, r.plan), "plan.dot");
    if (!plan) {
      row("plan unreadable", plan.error().to_string());
      continue;
    }
    kvp::pddl::ValidationOptions vopt;
    for (const auto& l : translation->links)
      vopt.branch_sources.push_back({l.observed, l.informed, l.establishers, l.assigners});
    auto v = kvp::pddl::validate(*task, *plan, vopt);
    const kn::TreeSize size = r.plan.tree_size();
    const bool ok = v && v->valid;
    std::string detail;
    if (!v) detail = v.error().to_string();
    if (v && !v->valid && v->failure) detail = v->failure->reason;
    if (v && v->valid && !v->exhaustive) detail = "validated on enumerated + sampled states";
    fmt::print("| {} | {} | {} | {:.2f} | {:.0f} | {:.0f} | {} | {} | {} |\n", family, name,
               ok ? "solved, validated" : "solved, INVALID", secs, size.steps, size.branches,
               size.max_depth_steps, v ? v->states_checked : 0, first_line(detail));
    if (ok) {
      ++fam.validated;
      if (bytes >= fam.largest_bytes) {
        fam.largest = name;
        fam.largest_s = secs;
        fam.largest_bytes = bytes;
      }
    }
  }
  fmt::print(
      "\n| family | instances | solved and validated | largest solved (by file size) | its "
      "time s |\n|---|---|---|---|---|\n");
  for (const auto& [name, fam] : families) {
    fmt::print("| {} | {} | {} | {} | {} |\n", name, fam.instances, fam.validated,
               fam.largest.empty() ? "-" : fam.largest,
               fam.largest.empty() ? "-" : fmt::format("{:.2f}", fam.largest_s));
  }
  return 0;
}
