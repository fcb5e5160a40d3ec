#pragma once
/// @file
/// The contingent planner: knowledge-level search producing plan trees (knowledge/README.md,
/// "Design note").
///
/// @code
///   auto compiled = compile_files("domain.kvp", "problem.kvp");
///   SymbolicOracle oracle(compiled->oracle);
///   PlannerOptions opt;
///   opt.time_limit_s = 10;
///   PlanResult r = plan(compiled->task, oracle, opt);
///   if (r.status == PlanStatus::kSolved) fmt::print("{}", to_text(compiled->task, r.plan));
/// @endcode
///
/// Thread safety: plan() uses only its arguments; several plan() calls may run concurrently on
/// one Task with distinct oracles. The cancel flag may be set from any thread.

#include <atomic>
#include <string>
#include <string_view>

#include "knowledge/explain.h"
#include "knowledge/extern_oracle.h"
#include "knowledge/plan_tree.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

enum class PlanStatus {
  kSolved,        ///< every branch of the returned tree reaches the goal
  kUnsolvable,    ///< the search space was exhausted: no plan exists (see the design note)
  kLimitReached,  ///< time limit, node limit or cancellation
  kInvalidInput,  ///< inconsistent initial knowledge
};
std::string_view to_string(PlanStatus s);

struct PlannerOptions {
  double time_limit_s = 60.0;                 ///< wall-clock seconds
  long node_limit = 20'000'000;               ///< generated search states, summed over all searches
  const std::atomic<bool>* cancel = nullptr;  ///< checked once per expansion
  /// Plan from this state instead of the task's initial state (not owned; must outlive plan()).
  /// The server uses it to replan from the knowledge reached during execution.
  const KnowledgeState* start = nullptr;
  bool goal_agenda = true;  ///< order goals by landmarks (off: one search for all)
  /// Each goal in the latest tier its orders allow rather than the earliest (goal_agenda.h):
  /// a goal nothing must follow no longer forces the first searches to clear its place.
  bool latest_goal_tiers = true;
  bool hill_climbing = true;        ///< enforced hill-climbing with helpful actions first
  bool eliminate_redundant = true;  ///< greedy action elimination on linear segments
  /// Window shortcuts after elimination (knowledge/plan_shortcut.h): a stretch of at most this
  /// many steps between branches is replaced by a shorter reordering of its actions reaching
  /// the same knowledge state (replayed with the closure under automatic actions,
  /// GroundAction::automatic, as the search does). 0 or 1: off.
  int shortcut_window = 6;
  bool reuse_subplans = true;  ///< reuse solved sub-plans across branches
  /// Plateau-escaping macros (Coles & Smith's Marvin): an action sequence that got hill-climbing
  /// off a plateau is generalised over its objects and tried again, instantiated from the
  /// helpful actions, before the breadth-first search of later plateaus
  /// (knowledge/planner_macros.cc).
  bool macros = true;
  /// Break the search's ties (h_add supporters, the order of helpful actions and successors)
  /// by ranks from the task's structure instead of by ids (knowledge/tie_ranks.h): the search
  /// is then the same for any renaming of the objects and any order of the problem's lines.
  /// Together with goal_role_ties (the roles first, these ranks within a role) the search is
  /// exactly the same under renaming and about as fast as by ids (random stacks n = 30: 0.1 s);
  /// alone, in hash order, it was far slower (generate.py stacking 100: 45 s). On since issue
  /// 15's fifth pass: the steps it added to Table 1 (n = 6, 7, 10: one each, a detour to
  /// perceive a second block) are removed by the window shortcuts (shortcut_window).
  bool structural_ties = true;
  /// Order equally good actions by the roles of their arguments (goal objects first, objects
  /// the initial fluents mention last; knowledge/role_ranks.h), then by id or, with
  /// structural_ties, by structural rank: the order of the problem's lines then no longer
  /// decides which of several equally helpful moves hill-climbing takes first.
  bool goal_role_ties = true;
  /// Also when the task has Kx sets: a reused sub-plan then also needs the state of every Kx
  /// component its conditions touch to be the same (planner_internal.h, ReuseCond). Off: no reuse
  /// in tasks with Kx sets (the behaviour before).
  bool reuse_with_kx = true;
  /// Also when the task has automatic actions (GroundAction::automatic, applied to a fixpoint
  /// after every step and branch): a reused sub-plan's regressed conditions must then survive
  /// that closure (planner_reuse.cc, Planner::absorb). Off: no reuse in such tasks (the
  /// behaviour before).
  bool reuse_with_closure = true;
  /// With reuse_with_closure: a regressed query that the closure made true after a step or
  /// branch is replaced by the premises of the rules that derived it (Planner::regress_closure),
  /// so the nodes before an inference-dependent branch get reuse conditions. Off: such a query
  /// is regressed unchanged, which leaves those nodes without one (the behaviour before).
  bool regress_closure = true;
  /// In a task with automatic actions: the FF heuristic takes knowledge of an atom that no
  /// step changes (only sound inference adds to it) as final, so it no longer plans to
  /// observe a known atom again and branch to its other value (FFHeuristic::
  /// set_monotone_atoms). After a bad outcome in wumpus that optimism sent the search around
  /// plateaus of h = 4-5 for tens of thousands of expansions. Off: the plain relaxation.
  bool monotone_knowledge = true;
  /// The FF heuristic does not branch on an atom the evaluated state knows when no step can make
  /// it unknown again (FFHeuristic::set_unforgotten_atoms): observing it again tells nothing.
  /// Off by default: it changes the searches of KVP tasks, which were measured without it; the
  /// PDDL front end turns it on (cloghuge: the first search never left a plateau of h = 6
  /// built on such observations).
  bool skip_known_branches = false;
  /// When no step can undo a known goal (every goal a K(p) query, no action deleting K(p);
  /// colorballs' trashed(o)): one goal tier per goal, in the agenda's order, so each search
  /// plans for one goal and the later goals' sub-plans are reused across its outcomes
  /// (knowledge/planner_stages.cc). Off: the agenda's tiers as they are.
  bool lasting_goals_one_by_one = true;
  /// The searches of every goal tier but the last take only actions that change an atom its
  /// goals depend on (backward relevance) and branch only on such atoms, in tasks whose
  /// conditions are all atom queries (no externs, terms or quantifiers). The last tier, and
  /// the whole-goal fallback whose exhaustion marks a state dead, keep every move. Off: every
  /// tier may use every move.
  bool tier_relevance = true;
  /// Re-searches from one state after a found path's branch outcome proved unsolvable (each
  /// marks one more state dead). Reaching the bound is a limit (kLimitReached), never a proof.
  int and_or_attempts = 10'000;
};

struct PlannerStats {
  double search_time_s = 0;
  long expanded = 0;
  long generated = 0;
  long evaluated = 0;
  long searches = 0;        ///< linear searches run (per goal tier and branch)
  long gbfs_fallbacks = 0;  ///< hill-climbing failures handed to best-first search
  long reused = 0;          ///< sub-plans reused across branches
  long extern_calls = 0;    ///< oracle evaluations (cache misses)
  long extern_cache_hits = 0;
  int goal_tiers = 0;
  long plan_steps = 0;           ///< step nodes stored (the DAG)
  long branch_points = 0;        ///< branch nodes stored
  double tree_steps = 0;         ///< step nodes of the unfolded tree
  double tree_leaves = 0;        ///< goal leaves of the unfolded tree
  size_t peak_memory_bytes = 0;  ///< peak bytes of search states held (estimate, see README)
};

struct PlanResult {
  PlanStatus status = PlanStatus::kUnsolvable;
  /// For kLimitReached / kInvalidInput / kUnsolvable: one line saying whether the search was
  /// complete, then the explanation's summary.
  std::string reason;
  /// For kLimitReached / kUnsolvable after a search: the structured form (knowledge/explain.h).
  FailureExplanation explanation;
  PlanTree plan;
  PlannerStats stats;
};

PlanResult plan(const Task& task, ExternOracle& oracle, const PlannerOptions& options = {});

}  // namespace kvp::knowledge
