#pragma once
// The `kvp` commands. Each returns the process exit code (common.h) and writes results to
// `out`, errors to `err`.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "client/cli/common.h"

namespace kvp::client::cli {

struct PlanArgs {
  std::string domain;
  std::string problem_file;  // read and sent as the problem text
  std::string goal;
  std::vector<std::string> robots;
  double time_limit = 0;  // seconds; 0: the server's default
  uint32_t max_replans = 0;
  std::string request_id;       // empty: generated
  std::string format = "text";  // of the printed plan: text, json, dot
  std::string output;           // plan file; empty: stdout
  bool no_world = false;        // plan from the problem alone (PlanOptions ignore_world)
  double deadline = 0;          // seconds until the terminal state; 0: none
  bool detach = false;          // execute: Ctrl-C leaves the request running
};

struct MonitorArgs {
  std::string request_id;  // empty: the most recent running request
  bool once = false;
  int frames = 0;              // 0: until the request ends
  std::string color = "auto";  // auto, always, never
};

struct ExportArgs {
  std::string request_id;
  std::string format = "json";  // json, dot, svg, png, text
  std::string output;           // empty or "-": stdout
  bool executed = false;        // pictures mark where the execution stands (JSON always has it)
};

/// `kvp plan` (execute false) and `kvp execute` (execute true).
int run_plan(const CommonOptions& common, const PlanArgs& args, bool execute, std::ostream& out,
             std::ostream& err);
int run_cancel(const CommonOptions& common, const std::string& request_id,
               const std::string& reason, std::ostream& out, std::ostream& err);
/// `format`: text, or json (one request: its latest plan and execution as a kvp-plan-1 document).
int run_status(const CommonOptions& common, const std::string& request_id,
               const std::string& format, std::ostream& out, std::ostream& err);
int run_monitor(const CommonOptions& common, const MonitorArgs& args, bool stdout_is_tty,
                std::ostream& out, std::ostream& err);
int run_export(const CommonOptions& common, const ExportArgs& args, std::ostream& out,
               std::ostream& err);

}  // namespace kvp::client::cli
