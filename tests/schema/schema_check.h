#pragma once
// Validates JSON documents against the plan schema with python3-jsonschema
// (tests/schema/validate_plan.py), from any test that has a producer's output.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace kvp::test {

struct SchemaCheck {
  int exit_code = -1;
  std::string output;  // the validator's report: one line per error, then a count
};

/// Writes each document to a file of its own and validates them all in one run.
inline SchemaCheck validate_plan_documents(const std::vector<std::string>& documents,
                                           bool lines = false) {
  namespace fs = std::filesystem;
  static int calls = 0;
  const fs::path dir = fs::temp_directory_path() /
                       ("kvp-schema-" + std::to_string(::getpid()) + "-" + std::to_string(++calls));
  fs::create_directories(dir);
  std::string command = std::string("python3 ") + KVP_SCHEMA_VALIDATOR + " " + KVP_PLAN_SCHEMA +
                        (lines ? " --lines" : "");
  for (size_t i = 0; i < documents.size(); ++i) {
    const auto file = dir / ("doc-" + std::to_string(i) + ".json");
    std::ofstream(file) << documents[i];
    command += " " + file.string();
  }
  const auto report = dir / "report.txt";
  command += " > " + report.string() + " 2>&1";
  SchemaCheck r;
  const int status = std::system(command.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(report);
  r.output.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove_all(dir);
  return r;
}

}  // namespace kvp::test
