#pragma once
// The `kvp` command line (CLI11): parses argv and runs one command.

#include <ostream>

namespace kvp::client::cli {

/// Runs `kvp` with the process's arguments; returns the exit code (common.h).
int run_app(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool stdout_is_tty);

}  // namespace kvp::client::cli
