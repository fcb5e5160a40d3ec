#pragma once
// Helpers shared by the PDDL tests: paths of the hand-written files under tests/pddl/data.

#include <string>

namespace kvp::pddl::test {

inline std::string data(const std::string& name) {
  return std::string(KVP_PDDL_TEST_DATA) + "/" + name;
}

}  // namespace kvp::pddl::test
