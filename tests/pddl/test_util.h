#pragma once
// Helpers shared by the PDDL tests: paths of the hand-written files under tests/pddl/data, and
// loading and grounding them.

#include <stdexcept>
#include <string>
#include <utility>

#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/translate.h"

namespace kvp::pddl::test {

inline std::string data(const std::string& name) {
  return std::string(KVP_PDDL_TEST_DATA) + "/" + name;
}

/// Loads and grounds the domain `d` and problem `p` under tests/pddl/data. Throws (which fails
/// the calling test with the error's text) when either step fails.
inline GroundTask ground_files(const std::string& d, const std::string& p) {
  auto input = load_pddl(data(d), data(p));
  if (!input) throw std::runtime_error("load: " + input.error().to_string());
  auto task = ground(*input);
  if (!task) throw std::runtime_error("ground: " + task.error().to_string());
  return std::move(*task);
}

/// Loads, grounds and translates the domain `d` and problem `p` (paths as given) with the
/// default TranslateOptions. Throws with the error's text when a step fails.
inline Translation translate_files(const std::string& d, const std::string& p) {
  auto input = load_pddl(d, p);
  if (!input) throw std::runtime_error(input.error().to_string());
  auto g = ground(*input);
  if (!g) throw std::runtime_error(g.error().to_string());
  auto t = to_knowledge_task(*g, TranslateOptions{});
  if (!t) throw std::runtime_error(t.error().to_string());
  return std::move(*t);
}

}  // namespace kvp::pddl::test
