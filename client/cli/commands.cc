#include "client/cli/commands.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "client/cli/interrupt.h"
#include "client/monitor_view.h"
#include "client/render.h"
#include "client/render_image.h"
#include "idl/msg/names.h"
#include "idl/schema/plan_json.h"

namespace kvp::client::cli {
namespace {

using namespace std::chrono_literals;

Result<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::kIo, fmt::format("cannot read {}", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result<void> write_output(const std::string& path, const std::string& text, std::ostream& out) {
  if (path.empty() || path == "-") {
    out << text;
    return {};
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f.good()) return fail(ErrorCode::kIo, fmt::format("cannot write {}", path));
  return {};
}

// `producer` only matters for JSON (the kvp-plan-1 document names what wrote it); `status`,
// where the execution stands, is in the JSON and, given to them, marked in the pictures.
Result<std::string> render(const msg::Plan& plan, const std::string& format,
                           const std::string& producer,
                           const msg::ExecutionStatus* status = nullptr,
                           const msg::ExecutionStatus* marked = nullptr) {
  if (format == "json") return plan_to_json(plan, status, producer).dump(2) + "\n";
  if (format == "dot") return render_dot(plan, marked);
  if (auto image = image_format(format)) return render_image(plan, marked, *image);
  return render_text(plan);
}

// A step of plan revision `revision`, always named with it ("[r2:3] grasp c2"): step ids of two
// revisions are different steps. The label comes from the plan of that revision, if known.
std::string describe_step(const msg::Plan* plan, uint32_t revision, uint32_t step_id) {
  const std::string ref = schema::step_ref(revision, step_id);
  if (plan && plan->revision == revision) {
    for (const auto& n : plan->nodes) {
      if (n.step_id == step_id) return fmt::format("[{}] {}", ref, node_label(n));
    }
  }
  return fmt::format("[{}]", ref);
}

// The revision a branch was taken in (an older server's status says none: its own).
uint32_t branch_revision(const msg::BranchTaken& b, const msg::ExecutionStatus& s) {
  return b.revision != 0 ? b.revision : s.revision;
}

// One line per status update of `kvp execute`; `plans` are the revisions printed so far.
std::string status_line(const msg::ExecutionStatus& s, const std::map<uint32_t, msg::Plan>& plans) {
  auto plan_of = [&](uint32_t revision) -> const msg::Plan* {
    auto it = plans.find(revision);
    return it == plans.end() ? nullptr : &it->second;
  };
  std::string line =
      fmt::format("[{}] revision {} {:3.0f}%", to_string(s.state), s.revision, s.progress * 100.0f);
  for (auto id : s.active_steps) {
    line += "  running " + describe_step(plan_of(s.revision), s.revision, id);
  }
  if (!s.branches.empty()) {
    line += "  branches:";
    for (const auto& b : s.branches) {
      line += fmt::format(" [{}]={}", schema::step_ref(branch_revision(b, s), b.step_id),
                          outcome_label(b.outcome));
    }
  }
  if (!s.reason.empty()) line += "  (" + s.reason + ")";
  return line + "\n";
}

// The server names a position in the problem text it was sent "request:ID:L:C" (in a goal
// "request:ID:goal:L:C", left as it is: the goal came from the command line). The CLI knows the
// file that text came from, and says that instead: "my.kvp:11:12".
std::string in_user_terms(std::string text, const std::string& request_id,
                          const std::string& problem_file) {
  if (problem_file.empty() || request_id.empty()) return text;
  const std::string prefix = "request:" + request_id + ":";
  for (size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at)) {
    const size_t after = at + prefix.size();
    if (after < text.size() && text[after] >= '0' && text[after] <= '9') {
      text.replace(at, prefix.size(), problem_file + ":");
      at += problem_file.size() + 1;
    } else {
      at = after;
    }
  }
  return text;
}

int finish(const Result<Outcome>& outcome, std::ostream& out, std::ostream& err,
           const std::string& problem_file) {
  if (!outcome) return report(err, outcome.error());
  const std::string reason =
      in_user_terms(outcome->reason, outcome->status.request_id, problem_file);
  out << "result: " << to_string(outcome->state);
  if (!reason.empty()) out << ": " << reason;
  out << "\n";
  if (!outcome->succeeded()) {
    err << "kvp: request " << outcome->status.request_id << " ended " << to_string(outcome->state)
        << (reason.empty() ? "" : ": " + reason) << "\n";
  }
  return exit_code(outcome->state);
}

// "r3" while executing on r3, "r3 (#2)" when two requests are served on r3 before it.
std::string robot_text(const std::string& robot, uint32_t queue_position) {
  return queue_position == 0 ? robot : fmt::format("{} (#{})", robot, queue_position);
}

}  // namespace

int run_plan(const CommonOptions& common, const PlanArgs& args, bool execute, std::ostream& out,
             std::ostream& err) {
  msg::PlanRequest req;
  req.request_id = args.request_id;
  req.domain = args.domain;
  req.goal = args.goal;
  req.robot_ids = args.robots;
  req.options.time_limit = args.time_limit;
  req.options.max_replans = args.max_replans;
  req.options.mode = execute ? msg::Mode::kPlanAndExecute : msg::Mode::kPlanOnly;
  req.options.ignore_world = args.no_world;
  if (!args.problem_file.empty()) {
    auto text = read_file(args.problem_file);
    if (!text) return report(err, text.error());
    req.problem = std::move(*text);
  }
  // A machine-readable plan on stdout stays clean: the commentary goes to stderr.
  std::ostream& info = args.format != "text" && args.output.empty() ? err : out;
  auto client = make_client(common);
  if (!client) return report(err, client.error());
  Timeouts timeouts;
  timeouts.answer = to_ms(common.timeout);
  timeouts.total = to_ms(args.deadline);
  auto handle = (*client)->request(req, {}, timeouts);
  if (!handle) return report(err, handle.error());

  // The main thread prints; the client's thread only collects (no interleaved output).
  uint32_t printed_revision = 0;
  uint64_t next_status = 0, seen = 0;
  std::string last_line;
  std::map<uint32_t, msg::Plan> plans;  // every revision printed, to name their steps
  auto print_plan = [&](const msg::Plan& received) -> int {
    if (received.revision <= printed_revision) return kExitOk;
    msg::Plan plan = received;
    plan.reason = in_user_terms(plan.reason, plan.request_id, args.problem_file);
    printed_revision = plan.revision;
    plans[plan.revision] = plan;
    if (plan.revision > 1) info << fmt::format("replanned: revision {}\n", plan.revision);
    auto text = render(plan, args.format, execute ? "kvp execute" : "kvp plan");
    if (!text) return report(err, text.error());
    if (auto ok = write_output(args.output, *text, out); !ok) return report(err, ok.error());
    if (!args.output.empty())
      info << fmt::format("plan revision {} written to {}\n", plan.revision, args.output);
    // The text form lists them itself; a file or a machine-readable plan says it beside.
    if (args.format != "text" || !args.output.empty()) info << render_world_overrides(plan);
    return kExitOk;
  };
  info << fmt::format("request {} sent to domain {}\n", handle->request_id(), common.domain_id);
  // Ctrl-C cancels what it started, unless --detach: a robot must not go on with a plan whose
  // operator has left.
  const bool cancel_on_interrupt = execute && !args.detach;
  if (cancel_on_interrupt) install_interrupt_handlers();
  bool cancel_sent = false;
  for (;;) {
    if (cancel_on_interrupt && interrupts() > 0 && !cancel_sent) {
      cancel_sent = true;
      info << fmt::format("interrupted: canceling request {} (Ctrl-C again to leave now)\n",
                          handle->request_id());
      info.flush();
      if (auto ok = (*client)->cancel(handle->request_id(), "interrupted (Ctrl-C on kvp execute)",
                                      to_ms(common.timeout));
          !ok) {
        err << fmt::format("kvp: cancel: {}\n", ok.error().message);
      }
    }
    seen = handle->wait_for_update(seen, 200ms);
    const auto plan = handle->latest_plan();
    if (plan) {
      if (int rc = print_plan(*plan); rc != kExitOk) return rc;
    }
    if (execute) {
      for (const auto& s : handle->statuses_since(next_status, next_status)) {
        // A server may repeat a status unchanged (e.g. while waiting for a robot): print once.
        auto line = in_user_terms(status_line(s, plans), s.request_id, args.problem_file);
        if (line != last_line) info << line;
        last_line = std::move(line);
      }
    }
    info.flush();
    if (handle->result().wait_for(0s) == std::future_status::ready) break;
  }
  if (cancel_on_interrupt) remove_interrupt_handlers();
  const auto& outcome = handle->result().get();
  if (outcome && outcome->plan) {
    if (int rc = print_plan(*outcome->plan); rc != kExitOk) return rc;
  }
  return finish(outcome, info, err, args.problem_file);
}

int run_cancel(const CommonOptions& common, const std::string& request_id,
               const std::string& reason, std::ostream& out, std::ostream& err) {
  auto client = make_client(common);
  if (!client) return report(err, client.error());
  // An id the server does not know is said at once, not after the whole --timeout.
  if (const Lookup l = look_up(**client, request_id, to_ms(common.timeout)); l != Lookup::kFound) {
    return report(err, lookup_error(**client, request_id, l, common.timeout));
  }
  Timeouts timeouts;
  timeouts.answer = to_ms(common.timeout);
  timeouts.total = to_ms(common.timeout);
  auto handle = (*client)->follow(request_id, {}, timeouts);
  if (!handle) return report(err, handle.error());
  if (auto ok = (*client)->cancel(request_id, reason, to_ms(common.timeout)); !ok) {
    return report(err, ok.error());
  }
  const auto& outcome = handle->result().get();
  if (!outcome) {
    const auto last = handle->latest_status();
    if (last && last->state == msg::RequestState::kCanceling) {
      out << fmt::format("request {} is canceling (not confirmed within {:.1f} s)\n", request_id,
                         common.timeout);
      return kExitTimeout;
    }
    return report(err,
                  last ? outcome.error() : classify_missing(**client, request_id, outcome.error()));
  }
  if (outcome->state == msg::RequestState::kCanceled) {
    out << fmt::format("request {} canceled\n", request_id);
    return kExitOk;
  }
  out << fmt::format("request {} had already ended: {}\n", request_id, to_string(outcome->state));
  return exit_code(outcome->state);
}

int run_status(const CommonOptions& common, const std::string& request_id,
               const std::string& format, std::ostream& out, std::ostream& err) {
  auto client = make_client(common);
  if (!client) return report(err, client.error());
  if (!request_id.empty()) {
    if (const Lookup l = look_up(**client, request_id, to_ms(common.timeout));
        l != Lookup::kFound) {
      return report(err, lookup_error(**client, request_id, l, common.timeout));
    }
    auto handle = (*client)->follow(request_id);
    if (!handle) return report(err, handle.error());
    auto s = handle->wait_for_status([](const msg::ExecutionStatus&) { return true; },
                                     to_ms(common.timeout));
    if (!s) {
      Error e{ErrorCode::kTimeout,
              fmt::format("no status of request {} within {:.1f} s", request_id, common.timeout)};
      return report(err, classify_missing(**client, request_id, e));
    }
    const auto plan = handle->latest_plan();
    if (format == "json") {
      // The latest plan with where its execution stands; before any plan, an empty pending one.
      msg::Plan shown;
      if (plan) {
        shown = *plan;
      } else {
        shown.request_id = s->request_id;
        shown.client_id = s->client_id;
        shown.revision = s->revision;
      }
      out << plan_to_json(shown, &*s, "kvp status").dump(2) << "\n";
      return kExitOk;
    }
    out << fmt::format(
        "request:  {}\nclient:   {}\nstate:    {}\nrevision: {}\nprogress: {:.0f}%\n",
        s->request_id, s->client_id, to_string(s->state), s->revision, s->progress * 100.0f);
    if (!s->reason.empty()) out << "reason:   " << s->reason << "\n";
    if (!s->robot_id.empty())
      out << "robot:    " << robot_text(s->robot_id, s->queue_position) << "\n";
    const msg::Plan* p = plan ? &*plan : nullptr;
    for (auto id : s->active_steps) {
      out << "running:  " << describe_step(p, s->revision, id) << "\n";
    }
    for (const auto& b : s->branches) {
      out << fmt::format("branch:   {} -> {}\n",
                         describe_step(p, branch_revision(b, *s), b.step_id),
                         outcome_label(b.outcome));
    }
    for (const auto& e : s->executed) {
      std::string line =
          fmt::format("executed: [{}] {}", schema::step_ref(e.revision, e.step_id), e.action);
      for (const auto& a : e.arguments) line += " " + a;
      line += fmt::format("  ({}/{})  {}", e.robot_id, to_string(e.role), to_string(e.state));
      if (e.end != msg::Time{}) {
        const double took =
            (e.end.sec - e.start.sec) + (double(e.end.nanosec) - e.start.nanosec) * 1e-9;
        line += fmt::format(" in {:.2f} s", took);
      }
      if (e.outcome.kind != msg::OutcomeKind::kNone) line += " -> " + outcome_label(e.outcome);
      out << line << "\n";
    }
    return kExitOk;
  }
  if (!wait_for_history(**client, to_ms(common.timeout))) {
    return report(err,
                  Error{ErrorCode::kTimeout, fmt::format("no server on domain {} within {:.1f} s",
                                                         common.domain_id, common.timeout)});
  }
  const auto list = (*client)->requests();
  if (list.empty()) {
    out << "no requests\n";
    return kExitOk;
  }
  out << fmt::format("{:<40} {:<10} {:>3} {:>5}  {:<16} {}\n", "REQUEST", "STATE", "REV", "DONE",
                     "ROBOT (QUEUE)", "CLIENT / REASON");
  for (const auto& r : list) {
    out << fmt::format("{:<40} {:<10} {:>3} {:>4.0f}%  {:<16} {}{}\n", r.request_id,
                       to_string(r.state), r.revision, r.progress * 100.0f,
                       r.robot_id.empty() ? "-" : robot_text(r.robot_id, r.queue_position),
                       r.client_id, r.reason.empty() ? "" : " / " + r.reason);
  }
  return kExitOk;
}

int run_monitor(const CommonOptions& common, const MonitorArgs& args, bool stdout_is_tty,
                std::ostream& out, std::ostream& err) {
  auto client = make_client(common);
  if (!client) return report(err, client.error());
  std::string id = args.request_id;
  if (id.empty()) {
    // The most recent running request, from the server's history. Nothing running is said at
    // once (exit kExitNotFound), rather than showing an old finished request as if it ran.
    if (!wait_for_history(**client, to_ms(common.timeout))) {
      return report(err,
                    Error{ErrorCode::kTimeout, fmt::format("no server on domain {} within {:.1f} s",
                                                           common.domain_id, common.timeout)});
    }
    const auto list = (*client)->requests();
    auto running = std::find_if(list.begin(), list.end(),
                                [](const RequestInfo& r) { return !msg::is_terminal(r.state); });
    if (running == list.end()) {
      std::string latest;
      if (!list.empty()) {
        latest = fmt::format("; the latest, {}, ended {} ('kvp monitor {}' shows it)",
                             list.front().request_id, to_string(list.front().state),
                             list.front().request_id);
      }
      return report(err,
                    Error{ErrorCode::kNotFound, fmt::format("no request is running on domain {}{}",
                                                            common.domain_id, latest)});
    }
    id = running->request_id;
  } else if (const Lookup l = look_up(**client, id, to_ms(common.timeout)); l != Lookup::kFound) {
    return report(err, lookup_error(**client, id, l, common.timeout));
  }
  auto handle = (*client)->follow(id);
  if (!handle) return report(err, handle.error());
  MonitorStyle style;
  style.color = args.color == "always" || (args.color == "auto" && stdout_is_tty);
  const int max_frames = args.once ? 1 : args.frames;
  int frames = 0;
  uint64_t seen = 0;
  std::string last_frame;
  for (;;) {
    uint64_t now_seen = handle->wait_for_update(seen, 500ms);
    // Plan and status travel separately: let a burst of samples settle into one frame.
    if (now_seen != seen) now_seen = handle->wait_for_update(now_seen, 30ms);
    const bool ended = handle->result().wait_for(0s) == std::future_status::ready;
    if (now_seen == seen && !ended) continue;
    seen = now_seen;
    const auto plan = handle->latest_plan();
    const auto status = handle->latest_status();
    // --once waits for a complete picture: the plan and a status of its revision.
    if (args.once && !ended && !(plan && status && status->revision <= plan->revision)) continue;
    if (ended && !handle->result().get()) {
      const auto& e = handle->result().get().error();
      return report(err, status ? e : classify_missing(**client, id, e));
    }
    // A frame identical to the last one (a repeated status) is not shown again.
    auto frame =
        render_monitor_frame(id, plan ? &*plan : nullptr, status ? &*status : nullptr, style);
    if (frame == last_frame && !ended) continue;
    if (stdout_is_tty) {
      out << "\x1b[H\x1b[2J";
    } else if (frames > 0) {
      out << "\n";
    }
    out << fmt::format("--- kvp monitor, frame {} ---\n", frames + 1);
    out << frame;
    last_frame = std::move(frame);
    out.flush();
    ++frames;
    if (max_frames > 0 && frames >= max_frames) return kExitOk;
    if (ended) return exit_code(handle->result().get()->state);
  }
}

int run_export(const CommonOptions& common, const ExportArgs& args, std::ostream& out,
               std::ostream& err) {
  auto client = make_client(common);
  if (!client) return report(err, client.error());
  if (const Lookup l = look_up(**client, args.request_id, to_ms(common.timeout));
      l != Lookup::kFound) {
    return report(err, lookup_error(**client, args.request_id, l, common.timeout));
  }
  auto handle = (*client)->follow(args.request_id);
  if (!handle) return report(err, handle.error());
  const auto deadline = std::chrono::steady_clock::now() + to_ms(common.timeout);
  std::optional<msg::Plan> plan;
  uint64_t seen = 0;
  while (!(plan = handle->latest_plan())) {
    if (std::chrono::steady_clock::now() >= deadline ||
        handle->result().wait_for(0s) == std::future_status::ready) {
      break;
    }
    seen = handle->wait_for_update(seen, 100ms);
  }
  if (!plan) {
    Error e{ErrorCode::kTimeout,
            fmt::format("no plan of request {} within {:.1f} s", args.request_id, common.timeout)};
    return report(err, classify_missing(**client, args.request_id, e));
  }
  // The status travels on its own topic: give it a moment after the plan so the execution is
  // marked (a plan-only request may have none: then the plan alone is written).
  const auto status_deadline = std::min(deadline, std::chrono::steady_clock::now() + 1s);
  auto status = handle->latest_status();
  while (!status && std::chrono::steady_clock::now() < status_deadline) {
    seen = handle->wait_for_update(seen, 50ms);
    status = handle->latest_status();
  }
  auto text = render(*plan, args.format, "kvp export", status ? &*status : nullptr,
                     args.executed && status ? &*status : nullptr);
  if (!text) return report(err, text.error());
  if (auto ok = write_output(args.output, *text, out); !ok) return report(err, ok.error());
  if (!args.output.empty() && args.output != "-") {
    err << fmt::format("plan {} revision {} written to {} ({})\n", args.request_id, plan->revision,
                       args.output, args.format);
  }
  return kExitOk;
}

}  // namespace kvp::client::cli
