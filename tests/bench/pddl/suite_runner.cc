// The CLG suite end to end through solve_pddl (knowledge/pddl/solve.h): every instance runs in a
// forked child, so a run that exceeds its time limit is killed (the planner's own limit is
// wall-clock inside the search; the kill also bounds loading, grounding and validation), a crash
// costs one row, and the child's peak RSS comes from wait4's ru_maxrss. Prints one row per
// instance and a coverage table per family.
//
// Usage: kvp_pddl_suite_runner [--time-limit S=10] [--suite DIR] [--family F]...
//                              [--memory-limit MB=0 (none)]
//                              [--static-oneofs-as-constraints | --oneofs-as-constraints]
//                              [--no-ex-falso] [--ex-falso-in-heuristic]
//                              [--inference-as-steps] [--agenda-tiers] [--no-tier-relevance]
//                              [--no-reuse-with-closure] [--no-regress-closure] [--shortcut-window
//                              N]
//                              [--branch-known-atoms]
// The last ones select TranslateOptions::exactly_one (default Kx sets), switch off
// TranslateOptions::ex_falso and TranslateOptions::inference_as_closure, and switch on
// TranslateOptions::ex_falso_in_heuristic, for comparisons; --agenda-tiers and
// --no-tier-relevance switch off PlannerOptions::lasting_goals_one_by_one and tier_relevance,
// --no-reuse-with-closure and --no-regress-closure PlannerOptions::reuse_with_closure and
// regress_closure, --branch-known-atoms PlannerOptions::skip_known_branches.
// Exit status: 0 when no plan failed validation, 1 otherwise, 77 when the suite is absent.
#include <fmt/core.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "knowledge/pddl/solve.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Outcome {
  // solved / invalid-plan / unsolvable / no-plan-found / limit / rejected / input error /
  // killed / crashed
  std::string status;
  double total_s = 0, plan_s = 0;
  long nodes = 0, branch_points = 0, depth = 0;
  double tree_steps = 0;
  long states = 0;
  bool exhaustive = false;
  double rss_mb = 0;
  std::string detail;
};

std::string one_line(std::string s, std::size_t max = 120) {
  for (char& c : s) {
    if (c == '\n' || c == '\t' || c == '|') c = ' ';
  }
  return s.size() > max ? s.substr(0, max) + "..." : s;
}

// Child side: solve, write one tab-separated record to `fd`.
bool g_ex_falso = true;
bool g_ex_falso_in_heuristic = false;
bool g_inference_as_closure = true;
bool g_reuse_with_closure = true;
bool g_regress_closure = true;
bool g_skip_known_branches = true;
bool g_lasting_goals_one_by_one = true;
bool g_tier_relevance = true;
int g_shortcut_window = 6;
kvp::pddl::TranslateOptions::ExactlyOne g_exactly_one =
    kvp::pddl::TranslateOptions::ExactlyOne::kKx;

// One result line to the parent: status, times, plan size, validation, detail (tab-separated).
void write_record(int fd, std::string record) {
  record += "\n";
  for (std::size_t off = 0; off < record.size();) {
    const ssize_t n = write(fd, record.data() + off, record.size() - off);
    if (n <= 0) break;
    off += static_cast<std::size_t>(n);
  }
}

[[noreturn]] void run_child(int fd, const std::string& domain, const std::string& problem,
                            double limit, long memory_mb) {
  if (memory_mb > 0) {
    // solve_pddl's own watchdog stops cleanly at the limit; the address-space limit (twice as
    // large: virtual memory exceeds the resident set) only catches what it cannot stop.
    const rlim_t bytes = static_cast<rlim_t>(memory_mb) * 2 * 1024 * 1024;
    const rlimit rl{bytes, bytes};
    setrlimit(RLIMIT_AS, &rl);
  }
  kvp::pddl::PddlSolveOptions opt;
  opt.time_limit_s = limit;
  opt.memory_limit_mb = memory_mb > 0 ? static_cast<std::size_t>(memory_mb) : 0;
  opt.translate.exactly_one = g_exactly_one;
  opt.translate.ex_falso = g_ex_falso;
  opt.translate.ex_falso_in_heuristic = g_ex_falso_in_heuristic;
  opt.translate.inference_as_closure = g_inference_as_closure;
  opt.reuse_with_closure = g_reuse_with_closure;
  opt.regress_closure = g_regress_closure;
  opt.skip_known_branches = g_skip_known_branches;
  opt.lasting_goals_one_by_one = g_lasting_goals_one_by_one;
  opt.tier_relevance = g_tier_relevance;
  opt.shortcut_window = g_shortcut_window;
  // As kvp-plan: when solve_pddl cannot return 0.3 s after a limit (releasing a large search
  // space, a phase that cannot be interrupted), the child reports the limit and exits.
  opt.on_unresponsive = [fd](const std::string& reason, std::size_t) {
    write_record(fd, fmt::format("limit\t0\t0\t0\t0\t0\t0\t0\t0\tno plan found ({}; stopped by "
                                 "the watchdog)",
                                 one_line(reason)));
    _exit(0);
  };
  std::string record;
  auto s = kvp::pddl::solve_pddl(domain, problem, opt);
  if (!s) {
    record =
        fmt::format("input error\t0\t0\t0\t0\t0\t0\t0\t0\t{}", one_line(s.error().to_string()));
  } else {
    std::string detail = s->reason;
    if (s->status == kvp::pddl::PddlStatus::kSolved && s->validation &&
        !s->validation->exhaustive) {
      detail = "validated on enumerated + sampled initial states";
    }
    if (s->status != kvp::pddl::PddlStatus::kSolved) {
      for (const std::string& n : s->notes) detail += "; " + n;
    }
    record = fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}", kvp::pddl::to_string(s->status),
                         s->times.total_s, s->times.plan_s, s->size.nodes, s->size.branch_points,
                         s->size.depth, s->size.tree_steps,
                         s->validation ? s->validation->states_checked : 0,
                         s->validation && s->validation->exhaustive ? 1 : 0, one_line(detail, 400));
  }
  write_record(fd, record);
  _exit(0);
}

Outcome run_one(const std::string& domain, const std::string& problem, double limit,
                double kill_after_s, long memory_mb) {
  Outcome out;
  int fds[2];
  if (pipe(fds) != 0) {
    out.status = "crashed";
    out.detail = "pipe failed";
    return out;
  }
  std::fflush(stdout);
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    run_child(fds[1], domain, problem, limit, memory_mb);
  }
  close(fds[1]);
  std::string text;
  bool killed = false;
  for (;;) {
    const double left = kill_after_s - std::chrono::duration<double>(Clock::now() - t0).count();
    if (left <= 0) {
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(left * 1000) + 1);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;  // timeout: loop re-checks the deadline
    char buf[4096];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) break;  // EOF: the child is done
    text.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int wstatus = 0;
  rusage ru{};
  while (wait4(pid, &wstatus, 0, &ru) < 0 && errno == EINTR) {
  }
  out.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  out.rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  if (killed) {
    out.status = "limit";
    out.detail = fmt::format("killed after {:.0f} s", kill_after_s);
    return out;
  }
  if (WIFSIGNALED(wstatus) || text.empty()) {
    out.status = "crashed";
    out.detail = WIFSIGNALED(wstatus) ? fmt::format("signal {}", WTERMSIG(wstatus))
                                      : std::string("no result");
    if (memory_mb > 0) out.detail += fmt::format(" (memory limit {} MB)", memory_mb);
    return out;
  }
  std::istringstream f(text);
  std::string field;
  std::vector<std::string> v;
  while (std::getline(f, field, '\t')) v.push_back(field);
  if (v.size() < 10) {
    out.status = "crashed";
    out.detail = "malformed result";
    return out;
  }
  out.status = v[0];
  out.plan_s = std::atof(v[2].c_str());
  out.nodes = std::atol(v[3].c_str());
  out.branch_points = std::atol(v[4].c_str());
  out.depth = std::atol(v[5].c_str());
  out.tree_steps = std::atof(v[6].c_str());
  out.states = std::atol(v[7].c_str());
  out.exhaustive = v[8] == "1";
  out.detail = v[9];
  if (!out.detail.empty() && out.detail.back() == '\n') out.detail.pop_back();
  return out;
}

struct Family {
  int instances = 0, solved = 0, rejected = 0, limit = 0, unsolvable = 0, no_plan_found = 0,
      other = 0;
  std::string largest;
  double largest_s = 0, largest_rss = 0;
  long largest_bytes = -1;
  double max_rss = 0;
  std::set<std::string> reasons;  // first words of rejections / unsolvable reasons
};

}  // namespace

int main(int argc, char** argv) {
  double limit = 10;
  long memory_mb = 0;
  std::string dir = std::string(KVP_SHARED_DATA) + "/contingent-clg";
  std::set<std::string> only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--time-limit" && i + 1 < argc) {
      limit = std::atof(argv[++i]);
    } else if (a == "--suite" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--family" && i + 1 < argc) {
      only.insert(argv[++i]);
    } else if (a == "--no-ex-falso") {
      g_ex_falso = false;
    } else if (a == "--inference-as-steps") {
      g_inference_as_closure = false;
    } else if (a == "--ex-falso-in-heuristic") {
      g_ex_falso_in_heuristic = true;
    } else if (a == "--static-oneofs-as-constraints") {
      g_exactly_one = kvp::pddl::TranslateOptions::ExactlyOne::kStaticAsConstraints;
    } else if (a == "--oneofs-as-constraints") {
      g_exactly_one = kvp::pddl::TranslateOptions::ExactlyOne::kAllAsConstraints;
    } else if (a == "--no-reuse-with-closure") {
      g_reuse_with_closure = false;
    } else if (a == "--no-regress-closure") {
      g_regress_closure = false;
    } else if (a == "--branch-known-atoms") {
      g_skip_known_branches = false;
    } else if (a == "--agenda-tiers") {
      g_lasting_goals_one_by_one = false;
    } else if (a == "--no-tier-relevance") {
      g_tier_relevance = false;
    } else if (a == "--shortcut-window" && i + 1 < argc) {
      g_shortcut_window = std::atoi(argv[++i]);
    } else if (a == "--memory-limit" && i + 1 < argc) {
      memory_mb = std::atol(argv[++i]);
    } else {
      fmt::print(stderr,
                 "usage: kvp_pddl_suite_runner [--time-limit S] [--suite DIR] [--family F]... "
                 "[--memory-limit MB] [--static-oneofs-as-constraints | --oneofs-as-constraints] "
                 "[--no-ex-falso] [--ex-falso-in-heuristic] [--inference-as-steps] "
                 "[--no-reuse-with-closure] [--no-regress-closure] [--branch-known-atoms] "
                 "[--shortcut-window N] "
                 "[--agenda-tiers] [--no-tier-relevance]\n");
      return 2;
    }
  }
  std::ifstream in(dir + "/instances.tsv");
  if (!in) {
    fmt::print(stderr, "cannot read {}/instances.tsv: suite not found, skipping\n", dir);
    return 77;
  }
  // The planner stops itself at `limit`; loading, grounding and validation come on top.
  const double kill_after = 2 * limit + 10;
  std::string line;
  std::getline(in, line);
  std::map<std::string, Family> families;
  int invalid = 0;
  const auto start = Clock::now();
  fmt::print(
      "| family | instance | status | time s | plan s | nodes | branch points | depth | "
      "tree steps | peak RSS MB | states checked | detail |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string suite, family, name, dom, prob, bytes_d, bytes_p;
    for (std::string* field : {&suite, &family, &name, &dom, &prob, &bytes_d, &bytes_p}) {
      std::getline(f, *field, '\t');
    }
    if (!only.empty() && !only.contains(family)) continue;
    const long bytes = std::atol(bytes_d.c_str()) + std::atol(bytes_p.c_str());
    const Outcome o = run_one(dir + "/" + dom, dir + "/" + prob, limit, kill_after, memory_mb);
    Family& fam = families[family];
    ++fam.instances;
    fam.max_rss = std::max(fam.max_rss, o.rss_mb);
    const bool solved = o.status == "solved";
    if (solved) {
      ++fam.solved;
      if (bytes >= fam.largest_bytes) {
        fam.largest = name;
        fam.largest_s = o.total_s;
        fam.largest_rss = o.rss_mb;
        fam.largest_bytes = bytes;
      }
    } else if (o.status == "rejected" || o.status == "input error") {
      ++fam.rejected;
    } else if (o.status == "limit") {
      ++fam.limit;
    } else if (o.status == "unsolvable") {
      ++fam.unsolvable;
    } else if (o.status == "no-plan-found") {
      ++fam.no_plan_found;
    } else {
      ++fam.other;
      if (o.status == "invalid-plan") ++invalid;
    }
    const std::string states =
        solved ? fmt::format("{}{}", o.states, o.exhaustive ? "" : " (sampled)") : "-";
    if (solved || o.status == "invalid-plan") {
      fmt::print("| {} | {} | {} | {:.2f} | {:.2f} | {} | {} | {} | {:.0f} | {:.0f} | {} | {} |\n",
                 family, name, o.status, o.total_s, o.plan_s, o.nodes, o.branch_points, o.depth,
                 o.tree_steps, o.rss_mb, states, one_line(o.detail));
    } else {
      fmt::print("| {} | {} | {} | {:.2f} | - | - | - | - | - | {:.0f} | - | {} |\n", family, name,
                 o.status, o.total_s, o.rss_mb, one_line(o.detail));
    }
    std::fflush(stdout);
  }
  fmt::print(
      "\n| family | instances | solved + validated | coverage | rejected | limit | unsolvable | "
      "no plan found (incomplete) | largest solved (by file size) | its time s | its peak RSS MB "
      "| max peak RSS MB |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int total = 0, total_solved = 0;
  for (const auto& [name, fam] : families) {
    total += fam.instances;
    total_solved += fam.solved;
    fmt::print("| {} | {} | {} | {:.0f}% | {} | {} | {} | {} | {} | {} | {} | {:.0f} |\n", name,
               fam.instances, fam.solved, 100.0 * fam.solved / fam.instances, fam.rejected,
               fam.limit, fam.unsolvable, fam.no_plan_found,
               fam.largest.empty() ? "-" : fam.largest,
               fam.largest.empty() ? "-" : fmt::format("{:.2f}", fam.largest_s),
               fam.largest.empty() ? "-" : fmt::format("{:.0f}", fam.largest_rss), fam.max_rss);
  }
  fmt::print("\n{} of {} solved and validated; {} invalid plans; time limit {} s; wall {:.0f} s\n",
             total_solved, total, invalid, limit,
             std::chrono::duration<double>(Clock::now() - start).count());
  return invalid == 0 ? 0 : 1;
}
