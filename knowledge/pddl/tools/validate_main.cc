// kvp-pddl-validate: checks a branching plan (Graphviz DOT, PO-PRP/CPOR form) against a CLG
// contingent PDDL domain and problem on every initial state (sampling beyond a bound).
// Exit status: 0 valid, 1 invalid, 2 bad input.
#include <fmt/core.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "knowledge/pddl/dot_reader.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/validator.h"

namespace {

constexpr const char* kUsage =
    "usage: kvp-pddl-validate DOMAIN.pddl PROBLEM.pddl PLAN.dot [--max-states N] [--samples N]"
    " [--seed S]\n";

bool parse_count(const char* text, std::size_t& out) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (end == text || *end != '\0') return false;
  out = static_cast<std::size_t>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  kvp::pddl::ValidationOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::size_t value = 0;
    if ((arg == "--max-states" || arg == "--samples" || arg == "--seed") && i + 1 < argc &&
        parse_count(argv[i + 1], value)) {
      if (arg == "--max-states") options.max_enumerated = value;
      if (arg == "--samples") options.samples = value;
      if (arg == "--seed") options.seed = value;
      ++i;
    } else if (!arg.empty() && arg[0] != '-') {
      files.push_back(arg);
    } else {
      fmt::print(stderr, "{}", kUsage);
      return 2;
    }
  }
  if (files.size() != 3) {
    fmt::print(stderr, "{}", kUsage);
    return 2;
  }
  auto input = kvp::pddl::load_pddl(files[0], files[1]);
  if (!input) {
    fmt::print(stderr, "{}\n", input.error().to_string());
    return 2;
  }
  for (const auto& w : input->warnings) fmt::print(stderr, "{}\n", w.to_string("warning"));
  auto task = kvp::pddl::ground(*input);
  if (!task) {
    fmt::print(stderr, "{}\n", task.error().to_string());
    return 2;
  }
  auto text = kvp::pddl::read_text_file(files[2]);
  if (!text) {
    fmt::print(stderr, "{}\n", text.error().to_string());
    return 2;
  }
  auto plan = kvp::pddl::read_dot_plan(*text, files[2]);
  if (!plan) {
    fmt::print(stderr, "{}\n", plan.error().to_string());
    return 2;
  }
  auto result = kvp::pddl::validate(*task, *plan, options);
  if (!result) {
    fmt::print(stderr, "{}\n", result.error().to_string());
    return 2;
  }
  const char* coverage = result->exhaustive ? "all" : "enumerated+sampled";
  if (result->valid) {
    fmt::print("valid: {} initial states checked ({})\n", result->states_checked, coverage);
    return 0;
  }
  fmt::print("invalid after {} initial states: {}", result->states_checked,
             result->failure ? result->failure->to_string() : "\n");
  return 1;
}
