// Stacking families for the knowledge-level planner (tests/bench/README.md, knowledge section):
// seeded random stack rearrangements over 3 positions and structured families, each row with
// search time, memory and pick-ups against the optimum; with --permute, the same problem with
// the block names permuted and every list shuffled (the time ratio shows order dependence).
//
// Usage: kvp_stacking_bench [--families seed,reverse,transfer,transfer-reversed,random]
//          [--sizes 4,6,8,10,20,30] [--seeds K] [--time-limit S] [--permute] [--exact-up-to N]
//          [--no-macros] [--structural-ties | --id-ties] [--no-role-ties] [--shortcut-window W]
//          [--earliest-goal-tiers] [--print-plans] [--deadlock-nodes N]
// --no-macros plans without the plateau-escaping macros (PlannerOptions::macros), the planner
// before issue 15's third pass, for before/after rows from one binary. --structural-ties
// breaks the search's ties by structural ranks (PlannerOptions::structural_ties); --no-role-ties
// turns off the goal-role tie order (PlannerOptions::goal_role_ties), the planner before issue
// 15's fourth pass; --id-ties the order by ids within a role; --shortcut-window 0 plans without
// the window shortcuts (PlannerOptions::shortcut_window, issue 15's fifth pass);
// --earliest-goal-tiers puts each goal in its earliest agenda tier (PlannerOptions::
// latest_goal_tiers off, the planner before issue 15's sixth pass); --print-plans prints every
// solved plan before its row. The optimum column says where it comes from (source): the
// family's formula, BFS (optimum_exact, up to --exact-up-to blocks), deadlocks (the exact
// optimum of stacking_deadlocks.h, its branch and bound limited to --deadlock-nodes nodes) or,
// when that limit stops it, bounds lo-hi; the ratio is then against lo. fvs: n + a minimum
// feedback vertex set of the once graph (a lower bound).
// Exit status 1 when a plan fails validation, a deadlock schedule fails its replay, or an
// optimum formula or the deadlock optimum disagrees with exhaustive search.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "knowledge/compile.h"
#include "knowledge/parser.h"
#include "knowledge/planner.h"
#include "knowledge/validator.h"
#include "stacking_deadlocks.h"
#include "stacking_families.h"

using namespace kvp::knowledge;
using kvp::bench::StackingInstance;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

double max_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

struct Run {
  PlanStatus status = PlanStatus::kUnsolvable;
  double search_s = 0;
  double cpu_s = 0;  // thread CPU time of plan(): steadier than search_s on a loaded box
  size_t memory = 0;
  long expanded = 0, evaluated = 0;
  int tiers = 0;
  int pickups = -1;
  bool valid = false;
  std::string error;
};

bool g_macros = true;
bool g_structural_ties = PlannerOptions{}.structural_ties;
int g_shortcut_window = PlannerOptions{}.shortcut_window;
bool g_role_ties = true;
bool g_latest_tiers = PlannerOptions{}.latest_goal_tiers;
bool g_print_plans = false;

Run run(const ast::Domain& domain, const std::string& text, double time_limit) {
  Run out;
  auto p = parse_problem(text, "generated.kvp");
  if (!p) {
    out.error = p.error().to_string();
    return out;
  }
  auto c = compile(domain, *p);
  if (!c) {
    out.error = c.error().to_string();
    return out;
  }
  SymbolicOracle oracle(c->oracle);
  PlannerOptions opt;
  opt.time_limit_s = time_limit;
  opt.macros = g_macros;
  opt.structural_ties = g_structural_ties;
  opt.shortcut_window = g_shortcut_window;
  opt.goal_role_ties = g_role_ties;
  opt.latest_goal_tiers = g_latest_tiers;
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  PlanResult r = plan(c->task, oracle, opt);
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  out.cpu_s = static_cast<double>(c1.tv_sec - c0.tv_sec) +
              1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
  out.status = r.status;
  out.search_s = r.stats.search_time_s;
  out.memory = r.stats.peak_memory_bytes;
  out.expanded = r.stats.expanded;
  out.evaluated = r.stats.evaluated;
  out.tiers = r.stats.goal_tiers;
  if (r.status == PlanStatus::kSolved) {
    SymbolicOracle check(c->oracle);
    out.valid = validate(c->task, r.plan, check).ok;
    out.pickups = 0;
    if (g_print_plans) fmt::print("{}\n", to_text(c->task, r.plan));
    for (const auto& node : r.plan.nodes())
      if (node.kind == PlanNode::Kind::kStep && c->task.actions()[node.action].name == "pickUp")
        ++out.pickups;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> families{"seed", "reverse", "transfer", "transfer-reversed", "random"};
  std::vector<int> sizes{4, 6, 8, 10, 20, 30};
  int seeds = 3, exact_up_to = 10;
  long deadlock_nodes = 20'000;
  double time_limit = 60;
  bool permute = false;
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (!std::strcmp(argv[i], "--families"))
      families = split(next());
    else if (!std::strcmp(argv[i], "--sizes")) {
      sizes.clear();
      for (const auto& s : split(next())) sizes.push_back(std::atoi(s.c_str()));
    } else if (!std::strcmp(argv[i], "--seeds"))
      seeds = std::atoi(next().c_str());
    else if (!std::strcmp(argv[i], "--time-limit"))
      time_limit = std::atof(next().c_str());
    else if (!std::strcmp(argv[i], "--exact-up-to"))
      exact_up_to = std::atoi(next().c_str());
    else if (!std::strcmp(argv[i], "--deadlock-nodes"))
      deadlock_nodes = std::atol(next().c_str());
    else if (!std::strcmp(argv[i], "--permute"))
      permute = true;
    else if (!std::strcmp(argv[i], "--no-macros"))
      g_macros = false;
    else if (!std::strcmp(argv[i], "--structural-ties"))
      g_structural_ties = true;
    else if (!std::strcmp(argv[i], "--id-ties"))
      g_structural_ties = false;
    else if (!std::strcmp(argv[i], "--shortcut-window"))
      g_shortcut_window = std::atoi(next().c_str());
    else if (!std::strcmp(argv[i], "--no-role-ties"))
      g_role_ties = false;
    else if (!std::strcmp(argv[i], "--earliest-goal-tiers"))
      g_latest_tiers = false;
    else if (!std::strcmp(argv[i], "--print-plans"))
      g_print_plans = true;
  }
  auto dt = read_text_file(std::string(KVP_DOMAINS_DIR) + "/mobile_manipulation.kvp");
  if (!dt) return 2;
  auto domain = parse_domain(*dt, "mobile_manipulation.kvp");
  if (!domain) return 2;
  int invalid = 0;
  fmt::print(
      "{:<18} {:>4} {:>4} {:>5} {:>9} {:>9} {:>9} {:>10} {:>8} {:>7} {:>9} {:>9} {:>5} {:>6} "
      "{:>6} {:>15}",
      "family", "n", "seed", "tiers", "search_s", "expanded", "evaluated", "memory_B", "rss_MB",
      "pickups", "optimum", "source", "fvs", "dl_nodes", "ratio", "valid", "status");
  if (permute)
    fmt::print(" {:>9} {:>9} {:>7} {:>6} {:>6} {:>6}", "perm_s", "perm_exp", "perm_pu", "t_x",
               "exp_x", "cpu_x");
  fmt::print("\n");
  for (const auto& fam : families)
    for (int n : sizes)
      for (int seed = 1; seed <= (fam == "random" ? seeds : 1); ++seed) {
        StackingInstance inst = kvp::bench::make_family(fam, n, static_cast<uint64_t>(seed));
        // The optimum: the family's formula, else exhaustive search where it runs, else the
        // deadlock optimum (stacking_deadlocks.h). The formulas, the deadlock optimum, its
        // schedule and the lower bounds are all checked against exhaustive search where it runs.
        std::string opt, source;
        int best = inst.known_optimum;
        const auto dl = kvp::bench::optimum_by_deadlocks(inst, deadlock_nodes);
        const int replayed = kvp::bench::replay_moves(inst, dl.moves);
        if (replayed != dl.optimum) {
          fmt::print("deadlock schedule failed: {} moves replayed, optimum {}\n", replayed,
                     dl.optimum);
          ++invalid;
        }
        if (best >= 0) {
          source = "formula";
        } else if (n <= exact_up_to) {
          best = kvp::bench::optimum_exact(inst, exact_up_to);
          source = "BFS";
        } else if (dl.complete) {
          best = dl.optimum;
          source = "deadlocks";
        }
        if (best >= 0) {
          opt = fmt::format("{}", best);
        } else {
          best = std::max({kvp::bench::lower_bound(inst), dl.fvs_bound, dl.lower});
          opt = fmt::format("{}-{}", best, dl.optimum);
          source = "bounds";
        }
        if (n <= exact_up_to) {
          int exact = kvp::bench::optimum_exact(inst, exact_up_to);
          int lb = kvp::bench::lower_bound(inst);
          if ((inst.known_optimum >= 0 && exact != inst.known_optimum) || lb > exact ||
              dl.fvs_bound > exact || (dl.complete && dl.optimum != exact)) {
            fmt::print(
                "optimum check failed: formula {}, exhaustive {}, lower bound {}, deadlocks {} "
                "(fvs {})\n",
                inst.known_optimum, exact, lb, dl.optimum, dl.fvs_bound);
            ++invalid;
          }
        } else if (inst.known_optimum >= 0 && dl.complete && dl.optimum != inst.known_optimum) {
          fmt::print("optimum check failed: formula {}, deadlocks {}\n", inst.known_optimum,
                     dl.optimum);
          ++invalid;
        }
        Run r = run(*domain, kvp::bench::problem_text(inst), time_limit);
        if (r.status == PlanStatus::kSolved && !r.valid) ++invalid;
        std::string status = r.error.empty() ? std::string(to_string(r.status)) : "error";
        fmt::print(
            "{:<18} {:>4} {:>4} {:>5} {:>9.4f} {:>9} {:>9} {:>10} {:>8.1f} {:>7} {:>9} {:>9} "
            "{:>5} {:>8} {:>6.3f} {:>6} {:>15}",
            fam, n, fam == "random" ? fmt::format("{}", seed) : "-", r.tiers, r.search_s,
            r.expanded, r.evaluated, r.memory, max_rss_mb(), r.pickups, opt, source,
            dl.fvs_complete ? fmt::format("{}", dl.fvs_bound) : fmt::format(">={}", dl.fvs_bound),
            dl.nodes, r.pickups > 0 ? static_cast<double>(r.pickups) / best : 0.0,
            r.status == PlanStatus::kSolved ? (r.valid ? "yes" : "NO") : "-", status);
        if (permute) {
          std::mt19937_64 rng(static_cast<uint64_t>(seed) * 7919 + static_cast<uint64_t>(n));
          std::vector<int> perm(n);
          for (int i = 0; i < n; ++i) perm[i] = i + 1;
          std::shuffle(perm.begin(), perm.end(), rng);
          std::vector<std::string> names;
          for (int i = 0; i < n; ++i) names.push_back(fmt::format("b{}", perm[i]));
          Run q = run(*domain, kvp::bench::problem_text(inst, names, rng() | 1), time_limit);
          if (q.status == PlanStatus::kSolved && !q.valid) ++invalid;
          // exp_x: the expansions' ratio, which the box's load does not blur; cpu_x: the
          // ratio of plan()'s thread CPU times, which it blurs less than t_x (wall clock).
          fmt::print(" {:>9.4f} {:>9} {:>7} {:>6.2f} {:>6.2f} {:>6.2f}", q.search_s, q.expanded,
                     q.pickups, r.search_s > 0 ? q.search_s / r.search_s : 0.0,
                     r.expanded > 0 ? static_cast<double>(q.expanded) / r.expanded : 0.0,
                     r.cpu_s > 0 ? q.cpu_s / r.cpu_s : 0.0);
        }
        fmt::print("\n");
        if (!r.error.empty()) fmt::print("  {}\n", r.error);
        std::fflush(stdout);
      }
  return invalid == 0 ? 0 : 1;
}
