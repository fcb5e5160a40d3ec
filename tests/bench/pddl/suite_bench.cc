// Loads and grounds every instance of the CLG contingent suite and prints one table row each:
// parse+check time, grounding time, task size. Usage: kvp_pddl_suite_bench [suite_dir]
#include <fmt/core.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/initial_states.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/translate.h"

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(KVP_SHARED_DATA) + "/contingent-clg";
  std::ifstream in(dir + "/instances.tsv");
  if (!in) {
    // 77: "skipped" for ctest (SKIP_RETURN_CODE), so a checkout without the data passes.
    fmt::print(stderr, "cannot read {}/instances.tsv: suite not found, skipping\n", dir);
    return 77;
  }
  std::string line;
  std::getline(in, line);
  fmt::print(
      "| family | instance | load ms | ground ms | atoms | actions | sensing | unknown | "
      "oneof | or | init states | knowledge level "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string suite, family, name, dom, prob;
    std::getline(f, suite, '\t');
    std::getline(f, family, '\t');
    std::getline(f, name, '\t');
    std::getline(f, dom, '\t');
    std::getline(f, prob, '\t');
    auto t0 = std::chrono::steady_clock::now();
    auto input = kvp::pddl::load_pddl(dir + "/" + dom, dir + "/" + prob);
    const double load_ms = ms_since(t0);
    if (!input) {
      fmt::print("| {} | {} | {:.1f} | - | - | - | - | - | - | - | - | {} |\n", family, name,
                 load_ms, input.error().to_string());
      continue;
    }
    t0 = std::chrono::steady_clock::now();
    auto task = kvp::pddl::ground(*input);
    const double ground_ms = ms_since(t0);
    if (!task) {
      fmt::print("| {} | {} | {:.1f} | {:.1f} | - | - | - | - | - | - | - | {} |\n", family, name,
                 load_ms, ground_ms, task.error().to_string());
      continue;
    }
    std::size_t sensing = 0;
    for (const auto& a : task->actions) sensing += a.observe.has_value();
    // Initial states, counted up to a bound (">N" beyond it).
    const std::size_t bound = 100'000;
    const std::size_t states = kvp::pddl::InitialStates(*task).count(bound + 1);
    const std::string states_text =
        states > bound ? fmt::format(">{}", bound) : fmt::format("{}", states);
    std::string knowledge;
    if (auto t = kvp::pddl::to_knowledge_task(*task); t) {
      knowledge = "translated";
      for (const std::string& n : t->notes) knowledge += "; " + n;
    } else {
      knowledge = "rejected: " + t.error().message;
    }
    fmt::print("| {} | {} | {:.1f} | {:.1f} | {} | {} | {} | {} | {} | {} | {} | {} |\n", family,
               name, load_ms, ground_ms, task->num_atoms(), task->actions.size(), sensing,
               task->unknown.size(), task->oneof.size(), task->clauses.size(), states_text,
               knowledge);
  }
  return 0;
}
