#pragma once
/// @file
/// One call from a contingent PDDL domain/problem pair to a validated branching plan:
/// load -> ground -> translate onto the knowledge level -> knowledge::plan -> independent
/// validation on every (or, beyond a bound, sampled) initial state consistent with :init.
/// This is the entry point of command-line tools (kvp-plan on .pddl files) and of the suite
/// runner (tests/bench/pddl).
///
/// @code
///   kvp::pddl::PddlSolveOptions opt;
///   opt.time_limit_s = 10;
///   auto s = kvp::pddl::solve_pddl("d.pddl", "p.pddl", opt);
///   if (!s) { std::cerr << s.error().to_string() << "\n"; return 2; }  // file:line:column
///   std::cout << kvp::pddl::to_json(*s);                                // or to_dot(*s)
///   return s->status == kvp::pddl::PddlStatus::kSolved ? 0 : 1;
/// @endcode
///
/// Thread safety: solve_pddl() uses only its arguments (one symbolic oracle of its own per
/// call), so several calls may run concurrently; the cancel flag may be set from any thread.

#include <atomic>
#include <cstddef>
#include <expected>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "knowledge/pddl/belief_search.h"
#include "knowledge/pddl/error.h"
#include "knowledge/pddl/plan_tree.h"
#include "knowledge/pddl/translate.h"
#include "knowledge/pddl/validator.h"

namespace kvp::pddl {

struct PddlSolveOptions {
  /// Wall-clock limit of the whole call (load to validation), seconds. A watchdog thread
  /// (watchdog.h) stops the planner and the validator when it passes; phases that cannot be
  /// interrupted (parsing, grounding, translation) are followed by a check.
  double time_limit_s = 60.0;
  /// Seconds already spent, before the call, that count toward time_limit_s (kvp-plan: the
  /// process's start-up, so that the limit counts from the command's start).
  double elapsed_before_s = 0;
  /// Bound on the process's resident memory, MB (0: none), watched like the time limit
  /// (sampled every 10 ms, so a run may exceed it by what it allocates in that time). It is
  /// the whole process's resident set: with concurrent calls it counts all of them.
  std::size_t memory_limit_mb = 0;
  /// Called (from the watchdog thread) when a limit was reached and the call is still busy
  /// `unresponsive_grace_s` later: inside a phase that cannot be interrupted, or releasing a
  /// large search space. Empty: the call just finishes. kvp-plan prints the limit status and
  /// exits from it.
  std::function<void(const std::string& reason, std::size_t peak_rss_bytes)> on_unresponsive;
  double unresponsive_grace_s = 0.3;
  long node_limit = 20'000'000;  ///< Planner generated-state limit.
  /// Planner re-searches from one state after unsolvable branch outcomes
  /// (knowledge::PlannerOptions::and_or_attempts); reaching it is a `kLimit`.
  int and_or_attempts = 10'000;
  const std::atomic<bool>* cancel = nullptr;  ///< Not owned; checked by the watchdog.
  /// knowledge::PlannerOptions::reuse_with_closure, regress_closure and shortcut_window, to
  /// measure them both ways (the suite runner's --no-reuse-with-closure, --no-regress-closure,
  /// --shortcut-window).
  bool reuse_with_closure = true;
  bool regress_closure = true;
  /// knowledge::PlannerOptions::skip_known_branches, on for PDDL (the suite runner's
  /// --branch-known-atoms turns it off).
  bool skip_known_branches = true;
  int shortcut_window = 6;
  /// knowledge::PlannerOptions::lasting_goals_one_by_one and tier_relevance, likewise (the
  /// suite runner's --agenda-tiers, --no-tier-relevance).
  bool lasting_goals_one_by_one = true;
  bool tier_relevance = true;
  TranslateOptions translate;  ///< How constructs beyond PKS are handled.
  /// The exact fallback run when the knowledge-level search is exhausted on an approximated
  /// translation (belief_search.h); its `cancel` is set by solve_pddl.
  BeliefSearchOptions belief_search;
  bool validate = true;  ///< Run the independent validator on a plan.
  /// Validator bounds (exhaustive up to max_enumerated initial states, then `samples` seeded
  /// random ones). Its branch_sources are filled by solve_pddl from the translation's links.
  ValidationOptions validation;
};

enum class PddlStatus {
  kSolved,       ///< A plan was found and passed the validator (or validation was off).
  kInvalidPlan,  ///< The planner returned a plan that the validator rejects (a bug: report it).
  /// Proven: the knowledge-level search space is exhausted and the translation is exact
  /// (Translation::incomplete is empty), so no contingent plan exists.
  kUnsolvable,
  /// The search space is exhausted, but the translation approximated something
  /// (PddlSolution::incomplete): a plan may exist. `reason` is "no plan found (incomplete:
  /// ...)". Never reported as "no plan exists".
  kNoPlanFound,
  kLimit,     ///< Time, memory or node limit, or cancellation: nothing proven either way.
  kRejected,  ///< A construct the knowledge level cannot express; `rejection` says where.
};
/// "solved", "invalid-plan", "unsolvable", "no-plan-found", "limit", "rejected".
[[nodiscard]] std::string_view to_string(PddlStatus s);

/// Wall-clock seconds per phase (0 for a phase that did not run).
struct PhaseTimes {
  double load_s = 0;
  double ground_s = 0;
  double translate_s = 0;
  double plan_s = 0;
  double validate_s = 0;
  double total_s = 0;
};

/// Size of a plan DAG and of the tree it unfolds to.
struct PlanSize {
  std::size_t nodes = 0;          ///< Stored nodes (actions, branches, goal leaves).
  std::size_t branch_points = 0;  ///< Stored branch nodes.
  double tree_steps = 0;          ///< Action steps of the unfolded tree (every path).
  double tree_branches = 0;       ///< Branch nodes of the unfolded tree.
  int depth = 0;                  ///< Most action steps on one root-to-leaf path.
};
/// Computes PlanSize (memoised over shared nodes; a plan must be acyclic).
[[nodiscard]] PlanSize plan_size(const PlanTree& plan);

/// Problem size after grounding and translation.
struct TaskSize {
  std::size_t atoms = 0;
  std::size_t actions = 0;          ///< Ground PDDL actions.
  std::size_t sensing_actions = 0;  ///< ... of which have `:observe`.
  std::size_t oneofs = 0;
  std::size_t clauses = 0;
  std::size_t knowledge_actions = 0;  ///< Knowledge-level actions (PDDL + inference actions).
};

struct PddlSolution {
  PddlStatus status = PddlStatus::kRejected;
  std::string reason;              ///< Why not solved (empty when solved).
  std::optional<Error> rejection;  ///< kRejected: the located cause (file:line:column).
  std::string domain_name, problem_name;
  std::string domain_file, problem_file;
  std::vector<std::string> notes;  ///< Loader warnings and translation approximations.
  PhaseTimes times;
  TaskSize task;
  long expanded = 0, generated = 0;     ///< Planner search statistics.
  long evaluated = 0;                   ///< Heuristic evaluations.
  long reused = 0;                      ///< Sub-plans reused by the planner.
  std::size_t planner_state_bytes = 0;  ///< Planner's estimate of the search states it held.
  std::size_t peak_rss_bytes = 0;       ///< Largest resident set size seen during the call.
  /// The translation's approximations that may lose plans (Translation::incomplete).
  std::vector<std::string> incomplete;
  /// The plan on PDDL actions (kSolved, kInvalidPlan): action nodes name ground PDDL actions;
  /// branch nodes (PlanNode::Kind::kObserve) name the atom whose observed value selects the
  /// child, observed by an earlier sensing action on the same path (the knowledge layer's
  /// form, which read_dot_plan and validate accept). Knowledge-only inference steps are not in
  /// it.
  PlanTree plan;
  PlanSize size;
  std::optional<ValidationResult> validation;  ///< When the validator ran.
};

/// Solves a domain/problem pair. Fails (Error with file:line:column) only when the files
/// cannot be read, parsed or checked; every later outcome, including a rejection by the
/// grounder or the translation, is a PddlSolution status.
[[nodiscard]] std::expected<PddlSolution, Error> solve_pddl(const std::string& domain_path,
                                                            const std::string& problem_path,
                                                            const PddlSolveOptions& options = {});

/// The plan as Graphviz DOT in the PO-PRP/CPOR form (PlanTree::to_dot): readable back by
/// read_dot_plan and kvp-pddl-validate. An empty digraph when there is no plan.
[[nodiscard]] std::string to_dot(const PddlSolution& solution);

/// The solution as one JSON object (schema: knowledge/pddl/README.md, "solve_pddl"):
/// {"status", "reason", "rejection": {file,line,column,message} | null, "domain", "problem",
///  "notes": [...], "times": {load_s,...}, "task": {...}, "search": {expanded, generated},
///  "plan": {"root": id | null, "size": {...}, "nodes": [{"id", "kind": "action", "action",
///  "args", "next"} | {"id", "kind": "branch", "atom", "predicate", "args", "if_true",
///  "if_false"} | {"id", "kind": "goal"}]}, "validation": {...} | null,
///  "incomplete": [...], "stats": {expanded, generated, evaluated, reused,
///  planner_state_bytes, peak_rss_bytes}}.
[[nodiscard]] std::string to_json(const PddlSolution& solution);

/// True when `path` names a PDDL file: extension .pddl (any case), or the first token of the
/// file (after whitespace and `;` comments) is `(define`. False when it cannot be read.
[[nodiscard]] bool looks_like_pddl(const std::string& path);

}  // namespace kvp::pddl
