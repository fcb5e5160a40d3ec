#include "client/cli/app.h"

#include <CLI/CLI.hpp>

#include "client/cli/commands.h"
#include "kvp/version.h"

namespace kvp::client::cli {
namespace {

void add_plan_options(CLI::App& cmd, PlanArgs& args) {
  cmd.add_option("-d,--domain", args.domain, "domain name the server knows")->required();
  auto* problem =
      cmd.add_option("-p,--problem", args.problem_file, "problem file (the domain's language)")
          ->check(CLI::ExistingFile);
  auto* goal = cmd.add_option("-g,--goal", args.goal, "goal formula, planned from the world state");
  problem->excludes(goal);
  goal->excludes(problem);
  cmd.add_option("-r,--robot", args.robots, "robot id (repeatable); none: the server chooses");
  cmd.add_option("--time-limit", args.time_limit, "seconds of planning; 0: the server's default")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--max-replans", args.max_replans, "replanning attempts; 0: server default");
  cmd.add_option("--request-id", args.request_id, "request id; default: generated");
  cmd.add_option("--format", args.format, "how to print the plan")
      ->check(CLI::IsMember({"text", "json", "dot"}));
  cmd.add_option("-o,--output", args.output, "write the plan to this file instead of stdout");
  cmd.add_flag("--no-world", args.no_world,
               "plan from the problem alone: the world state overrides none of its facts");
  cmd.add_option("--deadline", args.deadline, "seconds until the request must end; 0: none")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

int run_app(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool stdout_is_tty) {
  CLI::App app{"kvp: plan and execute with a KVP server over DDS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "kvp " KVP_VERSION);
  app.fallthrough();
  CommonOptions common;
  app.add_option("--domain-id", common.domain_id, "DDS domain id (0..230)")
      ->envname("KVP_DOMAIN_ID")
      ->check(CLI::Range(0, 230));
  app.add_option("--dds-config", common.dds_config,
                 "Cyclone DDS XML file (default: $KVP_DDS_CONFIG, else loopback)");
  app.add_option("--timeout", common.timeout, "seconds to wait for the server's answer")
      ->check(CLI::PositiveNumber);
  app.add_option("--client-id", common.client_id, "client id; default: generated");

  PlanArgs plan_args, execute_args;
  auto* plan = app.add_subcommand("plan", "request a plan and print it");
  add_plan_options(*plan, plan_args);
  auto* execute = app.add_subcommand("execute", "request a plan, execute it, show progress");
  add_plan_options(*execute, execute_args);
  execute->add_flag("--detach", execute_args.detach,
                    "Ctrl-C leaves the request running (default: Ctrl-C cancels it and waits for "
                    "CANCELED; a second Ctrl-C leaves at once)");

  std::string cancel_id, cancel_reason;
  auto* cancel = app.add_subcommand("cancel", "cancel a request (anyone's)");
  cancel->add_option("id", cancel_id, "request id")->required();
  cancel->add_option("--reason", cancel_reason, "why, for the server's log");

  std::string status_id;
  auto* status = app.add_subcommand("status", "list requests, or show one");
  status->add_option("id", status_id, "request id; none: list every request heard of");
  std::string status_format = "text";
  status->add_option("--format", status_format, "one request: text, or json (kvp-plan-1)")
      ->check(CLI::IsMember({"text", "json"}));

  MonitorArgs monitor_args;
  auto* monitor = app.add_subcommand("monitor", "live view of a running plan");
  monitor->add_option("id", monitor_args.request_id, "request id; none: the latest running one");
  auto* once = monitor->add_flag("--once", monitor_args.once, "print one frame and exit");
  monitor->add_option("--frames", monitor_args.frames, "exit after this many frames")
      ->check(CLI::PositiveNumber)
      ->excludes(once);
  monitor->add_option("--color", monitor_args.color, "ANSI colours")
      ->check(CLI::IsMember({"auto", "always", "never"}));

  ExportArgs export_args;
  auto* exp = app.add_subcommand("export", "write a request's latest plan to a file");
  exp->add_option("id", export_args.request_id, "request id")->required();
  exp->add_option("-f,--format", export_args.format, "file format")
      ->check(CLI::IsMember({"json", "dot", "svg", "png", "text"}));
  exp->add_option("-o,--output", export_args.output, "output file; default or '-': stdout");
  exp->add_flag("--executed", export_args.executed,
                "dot/svg/png: mark the executed path, the running and the failed step");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return kExitOk;
  } catch (const CLI::CallForAllHelp& e) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // Help of the subcommand that failed to parse, when there is one.
    err << "kvp: error: " << e.what() << "\n";
    err << "run 'kvp --help' or 'kvp <command> --help' for usage\n";
    return kExitUsage;
  }

  if (plan->parsed()) {
    if (plan_args.problem_file.empty() && plan_args.goal.empty()) {
      err << "kvp: error: plan needs --problem FILE or --goal FORMULA\n";
      return kExitUsage;
    }
    return run_plan(common, plan_args, false, out, err);
  }
  if (execute->parsed()) {
    if (execute_args.problem_file.empty() && execute_args.goal.empty()) {
      err << "kvp: error: execute needs --problem FILE or --goal FORMULA\n";
      return kExitUsage;
    }
    return run_plan(common, execute_args, true, out, err);
  }
  if (cancel->parsed()) return run_cancel(common, cancel_id, cancel_reason, out, err);
  if (status->parsed()) return run_status(common, status_id, status_format, out, err);
  if (monitor->parsed()) return run_monitor(common, monitor_args, stdout_is_tty, out, err);
  if (exp->parsed()) return run_export(common, export_args, out, err);
  err << "kvp: error: no command\n";
  return kExitUsage;
}

}  // namespace kvp::client::cli
