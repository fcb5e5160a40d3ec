#pragma once
// Runs a shell command line and collects its exit status and output (stdout and stderr), for
// tests of command-line tools.

#include <string>

namespace kvp::test {

struct CommandRun {
  int status = -1;  ///< exit status; -1 when it could not run or did not exit normally
  std::string out;  ///< stdout and stderr, interleaved
};

/// `command` is passed to /bin/sh with stderr redirected into stdout.
CommandRun run_command(const std::string& command);

}  // namespace kvp::test
