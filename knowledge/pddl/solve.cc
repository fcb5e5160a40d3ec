#include "knowledge/pddl/solve.h"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <fstream>
#include <functional>

#include "knowledge/extern_oracle.h"
#include "knowledge/pddl/grounder.h"
#include "knowledge/pddl/load.h"
#include "knowledge/pddl/watchdog.h"
#include "knowledge/plan_tree.h"
#include "knowledge/planner.h"

namespace kvp::pddl {
namespace {

namespace kn = kvp::knowledge;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The knowledge plan on PDDL actions. Steps of inference actions (no PDDL source) are
// skipped; shared nodes stay shared. Fails on a branch over an atom with no PDDL counterpart.
std::expected<PlanTree, std::string> to_pddl_plan(const GroundTask& task, const Translation& tr,
                                                  const kn::PlanTree& kplan) {
  std::vector<int> ground_atom(static_cast<std::size_t>(tr.task.num_atoms()), -1);
  for (std::size_t a = 0; a < tr.atom_of.size(); ++a) {
    ground_atom[static_cast<std::size_t>(tr.atom_of[a])] = static_cast<int>(a);
  }
  PlanTree out;  // add_* makes the first node added the root; overwritten at the end
  const auto& nodes = kplan.nodes();
  std::vector<int> memo(nodes.size(), -2);  // -2: not converted yet
  std::string failure;
  // Pre-order (a node is added before its children, so the root comes first), with an
  // explicit stack: a plan may have more steps on one path than the call stack has frames.
  // Each frame is the recursive "convert(k)"; `ret` is what the last finished frame returned.
  struct Frame {
    int k;
    int stage;   // 0: enter; 1: after an inference step's next; 2: after next; 3/4: branches
    int result;  // the node made for k
  };
  std::vector<Frame> stack;
  int ret = -1;
  stack.push_back({kplan.root(), 0, -1});
  while (!stack.empty()) {
    Frame& f = stack.back();
    const int k = f.k;
    if (f.stage == 0) {
      if (k < 0 || memo[static_cast<std::size_t>(k)] != -2) {
        ret = k < 0 ? -1 : memo[static_cast<std::size_t>(k)];
        stack.pop_back();
        continue;
      }
      const kn::PlanNode& n = nodes[static_cast<std::size_t>(k)];
      switch (n.kind) {
        case kn::PlanNode::Kind::kGoal:
          ret = out.add_goal();
          memo[static_cast<std::size_t>(k)] = ret;
          stack.pop_back();
          continue;
        case kn::PlanNode::Kind::kStep: {
          const std::size_t src = tr.source_action[static_cast<std::size_t>(n.action)];
          if (src == Translation::kNoSource) {  // a knowledge-only inference step
            f.stage = 1;
          } else {
            const GroundAction& g = task.actions[src];
            f.result = out.add_action(g.name, g.args);
            memo[static_cast<std::size_t>(k)] = f.result;
            f.stage = 2;
          }
          stack.push_back({n.next, 0, -1});  // invalidates f
          continue;
        }
        case kn::PlanNode::Kind::kBranch: {
          const int atom = ground_atom[static_cast<std::size_t>(n.atom)];
          if (atom < 0) {
            failure = "the plan branches on the auxiliary atom " + tr.task.atom_name(n.atom);
            memo[static_cast<std::size_t>(k)] = -1;
            ret = -1;
            stack.pop_back();
            continue;
          }
          const GroundAtomParts& parts = task.atoms[static_cast<std::size_t>(atom)];
          f.result = out.add_observe(parts.predicate, parts.args, -1, -1);
          memo[static_cast<std::size_t>(k)] = f.result;
          f.stage = 3;
          stack.push_back({n.if_true, 0, -1});  // invalidates f
          continue;
        }
      }
    }
    const kn::PlanNode& n = nodes[static_cast<std::size_t>(k)];
    if (f.stage == 1) {
      memo[static_cast<std::size_t>(k)] = ret;  // ret passes through unchanged
      stack.pop_back();
    } else if (f.stage == 2) {
      out.nodes[static_cast<std::size_t>(f.result)].next = ret;
      ret = f.result;
      stack.pop_back();
    } else if (f.stage == 3) {
      out.nodes[static_cast<std::size_t>(f.result)].if_true = ret;
      f.stage = 4;
      stack.push_back({n.if_false, 0, -1});  // invalidates f
    } else {
      out.nodes[static_cast<std::size_t>(f.result)].if_false = ret;
      ret = f.result;
      stack.pop_back();
    }
  }
  out.root = ret;
  if (!failure.empty()) return std::unexpected(failure);
  return out;
}

std::string json_string(const std::string& s) { return kn::json_quote(s); }

std::string json_strings(const std::vector<std::string>& v) {
  std::string o = "[";
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + json_string(v[i]);
  return o + "]";
}

std::string json_node_ref(int i) { return i < 0 ? "null" : fmt::format("{}", i); }

std::string json_number(double d) {
  if (!(d == d) || d > 1e300 || d < -1e300) return "null";  // NaN / inf are not JSON
  return fmt::format("{}", d);
}

}  // namespace

std::string_view to_string(PddlStatus s) {
  switch (s) {
    case PddlStatus::kSolved:
      return "solved";
    case PddlStatus::kInvalidPlan:
      return "invalid-plan";
    case PddlStatus::kUnsolvable:
      return "unsolvable";
    case PddlStatus::kNoPlanFound:
      return "no-plan-found";
    case PddlStatus::kLimit:
      return "limit";
    case PddlStatus::kRejected:
      return "rejected";
  }
  return "?";
}

PlanSize plan_size(const PlanTree& plan) {
  PlanSize s;
  s.nodes = plan.nodes.size();
  for (const PlanNode& n : plan.nodes) {
    if (n.kind == PlanNode::Kind::kObserve) ++s.branch_points;
  }
  struct Agg {
    double steps = 0, branches = 0;
    int depth = 0;
    bool done = false;
  };
  std::vector<Agg> memo(plan.nodes.size());
  // Post-order with an explicit stack (deep plans must not overflow the call stack).
  struct Frame {
    int i;
    int stage;  // 0: enter; 1: after next; 2: after if_true; 3: after if_false
    Agg t;      // the if_true result while the if_false one is computed
  };
  std::vector<Frame> stack{{plan.root, 0, {}}};
  Agg ret;
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (f.stage == 0) {
      if (f.i < 0 || memo[static_cast<std::size_t>(f.i)].done) {
        ret = f.i < 0 ? Agg{} : memo[static_cast<std::size_t>(f.i)];
        stack.pop_back();
        continue;
      }
      const PlanNode& n = plan.nodes[static_cast<std::size_t>(f.i)];
      if (n.kind == PlanNode::Kind::kAction) {
        f.stage = 1;
        stack.push_back({n.next, 0, {}});  // invalidates f
        continue;
      }
      if (n.kind == PlanNode::Kind::kObserve) {
        f.stage = 2;
        stack.push_back({n.if_true, 0, {}});  // invalidates f
        continue;
      }
      ret = Agg{0, 0, 0, true};  // a goal leaf
      memo[static_cast<std::size_t>(f.i)] = ret;
      stack.pop_back();
      continue;
    }
    const PlanNode& n = plan.nodes[static_cast<std::size_t>(f.i)];
    if (f.stage == 1) {
      ret.steps += 1;
      ret.depth += 1;
    } else if (f.stage == 2) {
      f.t = ret;
      f.stage = 3;
      stack.push_back({n.if_false, 0, {}});  // invalidates f
      continue;
    } else {
      Agg r;
      r.steps = f.t.steps + ret.steps;
      r.branches = f.t.branches + ret.branches + 1;
      r.depth = std::max(f.t.depth, ret.depth);
      ret = r;
    }
    ret.done = true;
    memo[static_cast<std::size_t>(f.i)] = ret;
    stack.pop_back();
  }
  const Agg a = ret;

  s.tree_steps = a.steps;
  s.tree_branches = a.branches;
  s.depth = a.depth;
  return s;
}

std::expected<PddlSolution, Error> solve_pddl(const std::string& domain_path,
                                              const std::string& problem_path,
                                              const PddlSolveOptions& options) {
  const auto start = Clock::now();
  PddlSolution sol;
  sol.domain_file = domain_path;
  sol.problem_file = problem_path;
  const auto limit = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
      std::max(0.0, options.time_limit_s - std::max(0.0, options.elapsed_before_s))));
  Watchdog watchdog(start + limit, options.memory_limit_mb << 20, options.cancel,
                    std::chrono::milliseconds(
                        static_cast<long>(std::max(0.0, options.unresponsive_grace_s) * 1000)),
                    options.on_unresponsive);
  auto finish = [&]() -> std::expected<PddlSolution, Error> {
    sol.times.total_s = since(start);
    sol.peak_rss_bytes = std::max(watchdog.peak_rss_bytes(), resident_bytes());
    return std::move(sol);
  };
  // A limit reached by the watchdog: "no plan found (time limit of 60 s reached in grounding)".
  auto limit_reason = [&](const char* phase) {
    std::string why = watchdog.reason();
    if (why == "time limit reached") {
      why = fmt::format("time limit of {} s reached", options.time_limit_s);
    }
    return fmt::format("no plan found ({} {})", why, phase);
  };
  auto stopped = [&](const char* phase) -> std::optional<std::expected<PddlSolution, Error>> {
    if (!watchdog.stop().load()) return std::nullopt;
    sol.status = PddlStatus::kLimit;
    sol.reason = limit_reason(phase);
    return finish();
  };
  auto reject = [&](const Error& e) {
    sol.status = PddlStatus::kRejected;
    sol.rejection = e;
    sol.reason = e.to_string();
    return finish();
  };

  auto t0 = Clock::now();
  auto input = load_pddl(domain_path, problem_path);
  sol.times.load_s = since(t0);
  if (!input) return std::unexpected(input.error());
  sol.domain_name = input->domain.name;
  sol.problem_name = input->problem.name;
  for (const Error& w : input->warnings) sol.notes.push_back(w.to_string("warning"));
  if (auto s = stopped("while loading")) return std::move(*s);

  t0 = Clock::now();
  auto task = ground(*input);
  sol.times.ground_s = since(t0);
  if (!task) return reject(task.error());
  sol.task.atoms = task->num_atoms();
  sol.task.actions = task->actions.size();
  for (const GroundAction& a : task->actions) sol.task.sensing_actions += a.observe ? 1 : 0;
  sol.task.oneofs = task->oneof.size();
  sol.task.clauses = task->clauses.size();
  if (auto s = stopped("while grounding")) return std::move(*s);

  t0 = Clock::now();
  auto tr = to_knowledge_task(*task, options.translate);
  sol.times.translate_s = since(t0);
  if (!tr) return reject(tr.error());
  sol.notes.insert(sol.notes.end(), tr->notes.begin(), tr->notes.end());
  sol.task.knowledge_actions = tr->task.actions().size();
  sol.incomplete = tr->incomplete;
  if (auto s = stopped("while translating")) return std::move(*s);

  kn::SymbolicOracle oracle(kn::SymbolicRules{});
  kn::PlannerOptions popt;
  // The planner's own clock is a second line: the watchdog's stop flag is the limit.
  popt.time_limit_s =
      std::max(0.0, options.time_limit_s - std::max(0.0, options.elapsed_before_s) - since(start));
  popt.node_limit = options.node_limit;
  popt.and_or_attempts = options.and_or_attempts;
  popt.reuse_with_closure = options.reuse_with_closure;
  popt.regress_closure = options.regress_closure;
  popt.skip_known_branches = options.skip_known_branches;
  popt.shortcut_window = options.shortcut_window;
  popt.lasting_goals_one_by_one = options.lasting_goals_one_by_one;
  popt.tier_relevance = options.tier_relevance;
  // Ties by id, not by structural rank: the ranks cost CPU on the CLG families (medpks150 5.7
  // against 4.6 s, colorballs-05-3 +31 % expansions; tests/bench/README.md, "Issue 15, fifth
  // pass"), and name-independence is a promise for KVP tasks, not for the PDDL suites.
  popt.structural_ties = false;
  popt.cancel = &watchdog.stop();
  t0 = Clock::now();
  const kn::PlanResult r = kn::plan(tr->task, oracle, popt);
  sol.times.plan_s = since(t0);
  sol.expanded = r.stats.expanded;
  sol.generated = r.stats.generated;
  sol.evaluated = r.stats.evaluated;
  sol.reused = r.stats.reused;
  sol.planner_state_bytes = r.stats.peak_memory_bytes;
  std::optional<PlanTree> fallback_plan;  // from the exact belief-state search
  switch (r.status) {
    case kn::PlanStatus::kSolved:
      break;
    case kn::PlanStatus::kUnsolvable:
      // Exhausting the knowledge-level search proves nothing about the PDDL problem when the
      // translation lost information on the way.
      if (!sol.incomplete.empty()) {
        // The exact fallback (belief_search.h) on small tasks: a plan, or a proof.
        BeliefSearchOptions bopt = options.belief_search;
        bopt.cancel = &watchdog.stop();
        BeliefSearchResult b = belief_search(*task, bopt);
        sol.times.plan_s = since(t0);  // both searches
        sol.notes.push_back(b.summary);
        sol.expanded += b.expanded;
        sol.generated += b.generated;
        if (b.status == BeliefStatus::kSolved) {
          fallback_plan = std::move(b.plan);
          break;
        }
        if (b.status == BeliefStatus::kUnsolvable) {
          sol.status = PddlStatus::kUnsolvable;
          sol.reason = "no contingent plan exists (" + b.summary + ")";
          return finish();
        }
        if (watchdog.stop().load()) {
          sol.status = PddlStatus::kLimit;
          sol.reason = limit_reason("in the exact belief-state search");
          return finish();
        }
        sol.status = PddlStatus::kNoPlanFound;
        std::string why;
        for (const std::string& i : sol.incomplete) why += (why.empty() ? "" : "; ") + i;
        sol.reason = "no plan found (incomplete: " + why + "; " + b.summary + ")";
        return finish();
      }
      sol.status = PddlStatus::kUnsolvable;
      sol.reason = r.reason.empty() ? "no plan exists at the knowledge level" : r.reason;
      return finish();
    case kn::PlanStatus::kLimitReached:
      sol.status = PddlStatus::kLimit;
      sol.reason = watchdog.stop().load() ? limit_reason("while planning")
                                          : "no plan found (" + r.reason + ")";
      return finish();
    case kn::PlanStatus::kInvalidInput:
      return reject(make_error(problem_path, {}, "inconsistent initial knowledge: " + r.reason));
  }

  auto plan = fallback_plan ? std::expected<PlanTree, std::string>(std::move(*fallback_plan))
                            : to_pddl_plan(*task, *tr, r.plan);
  if (!plan) {
    sol.status = PddlStatus::kInvalidPlan;
    sol.reason = plan.error();
    return finish();
  }
  sol.plan = std::move(*plan);
  sol.size = plan_size(sol.plan);
  sol.status = PddlStatus::kSolved;
  if (!options.validate) return finish();

  ValidationOptions vopt = options.validation;
  vopt.cancel = &watchdog.stop();
  vopt.branch_sources.clear();
  for (const ObservationLink& l : tr->links) {
    vopt.branch_sources.push_back({l.observed, l.informed, l.establishers, l.assigners});
  }
  t0 = Clock::now();
  auto v = validate(*task, sol.plan, vopt);
  sol.times.validate_s = since(t0);
  if (!v) {
    sol.status = PddlStatus::kInvalidPlan;
    sol.reason = v.error().to_string();
    return finish();
  }
  sol.validation = *v;
  if (v->cancelled) {
    // A plan that was not validated is not reported as solved.
    sol.status = PddlStatus::kLimit;
    sol.reason = limit_reason("while validating the plan found");
    return finish();
  }
  if (!v->valid) {
    sol.status = PddlStatus::kInvalidPlan;
    sol.reason = v->failure ? v->failure->to_string() : "the validator rejects the plan";
  }
  return finish();
}

std::string to_dot(const PddlSolution& solution) { return solution.plan.to_dot(); }

std::string to_json(const PddlSolution& s) {
  std::string o = "{\n";
  o += fmt::format("  \"status\": {},\n", json_string(std::string(to_string(s.status))));
  o += fmt::format("  \"reason\": {},\n", json_string(s.reason));
  if (s.rejection) {
    o += fmt::format(
        "  \"rejection\": {{\"file\": {}, \"line\": {}, \"column\": {}, \"message\": {}}},\n",
        json_string(s.rejection->file), s.rejection->where.line, s.rejection->where.column,
        json_string(s.rejection->message));
  } else {
    o += "  \"rejection\": null,\n";
  }
  o += fmt::format("  \"domain\": {{\"name\": {}, \"file\": {}}},\n", json_string(s.domain_name),
                   json_string(s.domain_file));
  o += fmt::format("  \"problem\": {{\"name\": {}, \"file\": {}}},\n", json_string(s.problem_name),
                   json_string(s.problem_file));
  o += fmt::format("  \"notes\": {},\n", json_strings(s.notes));
  const PhaseTimes& t = s.times;
  o += fmt::format(
      "  \"times\": {{\"load_s\": {}, \"ground_s\": {}, \"translate_s\": {}, \"plan_s\": {}, "
      "\"validate_s\": {}, \"total_s\": {}}},\n",
      json_number(t.load_s), json_number(t.ground_s), json_number(t.translate_s),
      json_number(t.plan_s), json_number(t.validate_s), json_number(t.total_s));
  o += fmt::format(
      "  \"task\": {{\"atoms\": {}, \"actions\": {}, \"sensing_actions\": {}, \"oneofs\": {}, "
      "\"clauses\": {}, \"knowledge_actions\": {}}},\n",
      s.task.atoms, s.task.actions, s.task.sensing_actions, s.task.oneofs, s.task.clauses,
      s.task.knowledge_actions);
  o += fmt::format("  \"search\": {{\"expanded\": {}, \"generated\": {}}},\n", s.expanded,
                   s.generated);
  o += fmt::format("  \"incomplete\": {},\n", json_strings(s.incomplete));
  o += fmt::format(
      "  \"stats\": {{\"expanded\": {}, \"generated\": {}, \"evaluated\": {}, \"reused\": {}, "
      "\"planner_state_bytes\": {}, \"peak_rss_bytes\": {}}},\n",
      s.expanded, s.generated, s.evaluated, s.reused, s.planner_state_bytes, s.peak_rss_bytes);
  const bool has_plan = s.status == PddlStatus::kSolved || s.status == PddlStatus::kInvalidPlan;
  if (has_plan) {
    o += fmt::format(
        "  \"plan\": {{\n    \"root\": {},\n    \"size\": {{\"nodes\": {}, \"branch_points\": "
        "{}, \"tree_steps\": {}, \"tree_branches\": {}, \"depth\": {}}},\n    \"nodes\": [",
        json_node_ref(s.plan.root), s.size.nodes, s.size.branch_points,
        json_number(s.size.tree_steps), json_number(s.size.tree_branches), s.size.depth);
    for (std::size_t i = 0; i < s.plan.nodes.size(); ++i) {
      const PlanNode& n = s.plan.nodes[i];
      o += i ? ",\n      " : "\n      ";
      switch (n.kind) {
        case PlanNode::Kind::kGoal:
          o += fmt::format("{{\"id\": {}, \"kind\": \"goal\"}}", i);
          break;
        case PlanNode::Kind::kAction:
          o += fmt::format(
              "{{\"id\": {}, \"kind\": \"action\", \"action\": {}, \"args\": {}, \"label\": {}, "
              "\"next\": {}}}",
              i, json_string(n.action), json_strings(n.args), json_string(n.label()),
              json_node_ref(n.next));
          break;
        case PlanNode::Kind::kObserve:
          o += fmt::format(
              "{{\"id\": {}, \"kind\": \"branch\", \"atom\": {}, \"predicate\": {}, \"args\": {}, "
              "\"if_true\": {}, \"if_false\": {}}}",
              i, json_string(n.label()), json_string(n.action), json_strings(n.args),
              json_node_ref(n.if_true), json_node_ref(n.if_false));
          break;
      }
    }
    o += "\n    ]\n  },\n";
  } else {
    o += "  \"plan\": null,\n";
  }
  if (s.validation) {
    const ValidationResult& v = *s.validation;
    o += fmt::format(
        "  \"validation\": {{\"valid\": {}, \"states_checked\": {}, \"exhaustive\": {}, "
        "\"failure\": {}}}\n",
        v.valid ? "true" : "false", v.states_checked, v.exhaustive ? "true" : "false",
        v.failure ? json_string(v.failure->to_string()) : "null");
  } else {
    o += "  \"validation\": null\n";
  }
  return o + "}\n";
}

bool looks_like_pddl(const std::string& path) {
  std::string ext = path.size() >= 5 ? path.substr(path.size() - 5) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pddl") return true;
  std::ifstream in(path);
  if (!in) return false;
  // Skip whitespace and `;` comments, then compare the first token, case-insensitively.
  std::string head;
  char c = 0;
  while (in.get(c)) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (c == ';') {
      std::string rest;
      std::getline(in, rest);
      continue;
    }
    head.push_back(c);
    break;
  }
  if (head != "(") return false;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {
  }
  std::string word(1, c);
  for (int i = 0; i < 5 && in.get(c); ++i) word.push_back(c);
  std::transform(word.begin(), word.end(), word.begin(),
                 [](unsigned char x) { return static_cast<char>(std::tolower(x)); });
  if (word != "define") return false;
  // "define" must end the token.
  return !in.get(c) || std::isspace(static_cast<unsigned char>(c)) || c == '(';
}

}  // namespace kvp::pddl
