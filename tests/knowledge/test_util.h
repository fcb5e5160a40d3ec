#pragma once
// Helpers for knowledge tests: compile from strings or deploy/domains files, plan, validate.
#include <gtest/gtest.h>

#include <string>

#include <fmt/format.h>
#include "knowledge/compile.h"
#include "knowledge/parser.h"

#include "knowledge/planner.h"
#include "knowledge/validator.h"

namespace kvp::knowledge::testing {

inline std::string domains_dir() { return KVP_DOMAINS_DIR; }
using kvp::knowledge::read_text_file;

inline CompiledProblem compile_text(const std::string& domain, const std::string& problem) {
  auto d = parse_domain(domain, "domain.kvp");
  EXPECT_TRUE(d) << d.error().to_string();
  auto p = parse_problem(problem, "problem.kvp");
  EXPECT_TRUE(p) << p.error().to_string();
  auto c = compile(*d, *p);
  EXPECT_TRUE(c) << c.error().to_string();
  return std::move(*c);
}

inline CompiledProblem compile_deploy(const std::string& domain, const std::string& problem) {
  auto c = compile_files(domains_dir() + "/" + domain, domains_dir() + "/" + problem);
  EXPECT_TRUE(c) << c.error().to_string();
  return std::move(*c);
}

/// Plans and, when solved, checks the plan with the independent validator.
inline PlanResult plan_and_validate(const CompiledProblem& c, PlannerOptions opt = {}) {
  SymbolicOracle oracle(c.oracle);
  PlanResult r = plan(c.task, oracle, opt);
  if (r.status == PlanStatus::kSolved) {
    SymbolicOracle check(c.oracle);
    ValidationResult v = validate(c.task, r.plan, check);
    EXPECT_TRUE(v.ok) << v.message << "\n" << to_text(c.task, r.plan);
  }
  return r;
}

inline int count_steps_named(const Task& task, const PlanTree& plan, const std::string& name) {
  int n = 0;
  for (ActionId a : plan.first_path())
    if (task.actions()[a].name == name) ++n;
  return n;
}

}  // namespace kvp::knowledge::testing
