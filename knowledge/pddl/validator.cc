#include "knowledge/pddl/validator.h"

#include <fmt/core.h>

#include <algorithm>
#include <random>

#include "knowledge/pddl/initial_states.h"

namespace kvp::pddl {
namespace {

std::string literal_text(const GroundTask& task, const GroundLiteral& l) {
  const std::string& name = task.atom_names[static_cast<std::size_t>(l.atom)];
  return l.positive ? name : "(not " + name + ")";
}

// Names the literals of `f` that are false in `s` (for conjunctions; otherwise the formula).
std::string why_false(const GroundTask& task, const GroundFormula& f, const State& s) {
  if (f.kind == GroundFormula::Kind::kFalse) return "it can never hold";
  std::vector<GroundLiteral> lits;
  if (!f.is_conjunction_of_literals()) return "a disjunctive condition is false";
  f.collect_literals(lits);
  std::string out;
  for (const GroundLiteral& l : lits) {
    if (s[static_cast<std::size_t>(l.atom)] == l.positive) continue;
    if (!out.empty()) out += ", ";
    out += literal_text(task, l);
  }
  return out + " false";
}

class Simulator {
 public:
  Simulator(const GroundTask& task, const PlanTree& plan, const ValidationOptions& options)
      : task_(task),
        plan_(plan),
        options_(options),
        resolved_(plan.nodes.size(), -2),
        atom_of_(plan.nodes.size(), -2) {}

  // Runs one initial state; returns the failure, if any.
  std::optional<ValidationFailure> run(const State& initial) {
    State s = initial;
    observed_.assign(task_.num_atoms(), false);
    informed_valid_.assign(task_.num_atoms(), false);
    informed_value_.assign(task_.num_atoms(), false);
    claim_.assign(options_.branch_sources.size(), false);
    std::vector<std::string> trace;
    int node = plan_.root;
    auto fail = [&](std::string reason) {
      ValidationFailure f;
      f.reason = std::move(reason);
      f.node = node;
      f.trace = std::move(trace);
      for (int a : task_.unknown) {
        if (initial[static_cast<std::size_t>(a)]) {
          f.initial_true.push_back(task_.atom_names[static_cast<std::size_t>(a)]);
        }
      }
      return f;
    };
    for (std::size_t steps = 0;; ++steps) {
      if (steps > options_.max_steps) {
        return fail(fmt::format("more than {} steps: the plan has a cycle", options_.max_steps));
      }
      if (node < 0) {
        if (task_.goal.holds(s)) return std::nullopt;
        return fail("the plan ends but the goal is not reached: " +
                    why_false(task_, task_.goal, s));
      }
      const PlanNode& n = plan_.nodes[static_cast<std::size_t>(node)];
      if (n.kind == PlanNode::Kind::kGoal) {
        if (task_.goal.holds(s)) return std::nullopt;
        return fail(fmt::format("goal leaf '{}' reached but the goal is not: {}", n.id,
                                why_false(task_, task_.goal, s)));
      }
      if (n.kind == PlanNode::Kind::kObserve && resolve(node) < 0 && branch_atom(node) >= 0) {
        // A branch on an atom (the knowledge layer's DOT form: the sensing step comes first).
        const int atom = branch_atom(node);
        const auto at = static_cast<std::size_t>(atom);
        if (!observed_[at] && !informed_valid_[at]) {
          return fail(
              fmt::format("node '{}' branches on {}, which no earlier step observed (or "
                          "it changed since)",
                          n.id, task_.atom_names[at]));
        }
        // Directly observed and unchanged: its value is the observation; else the linked
        // observation's value (which may differ from the hidden truth if the link is wrong).
        const bool value = observed_[at] ? s[at] : informed_value_[at];
        trace.push_back(fmt::format("{} = {}", task_.atom_names[static_cast<std::size_t>(atom)],
                                    value ? "true" : "false"));
        const int child = value ? n.if_true : n.if_false;
        if (child < 0) {
          return fail(fmt::format("node '{}': the plan has no branch for {} = {}", n.id,
                                  task_.atom_names[static_cast<std::size_t>(atom)],
                                  value ? "true" : "false"));
        }
        node = child;
        continue;
      }
      const int a = resolve(node);
      if (a < 0) {
        return fail(
            fmt::format("node '{}': no ground action {} (unknown, or never applicable "
                        "so pruned by grounding)",
                        n.id, n.label()));
      }
      const GroundAction& act = task_.actions[static_cast<std::size_t>(a)];
      if (!act.precondition.holds(s)) {
        return fail(fmt::format("node '{}': precondition of {} is not satisfied: {}", n.id,
                                act.label(), why_false(task_, act.precondition, s)));
      }
      const State before = options_.branch_sources.empty() ? State{} : s;
      apply(act, s);
      if (!options_.branch_sources.empty()) {
        if (auto wrong = track_sources(static_cast<std::size_t>(a), before, s)) {
          return fail(fmt::format("node '{}': {}", n.id, *wrong));
        }
      }
      if (n.kind == PlanNode::Kind::kAction) {
        trace.push_back(act.label());
        node = n.next;
        continue;
      }
      if (!act.observe) {
        return fail(
            fmt::format("node '{}' branches on {}, which senses nothing", n.id, act.label()));
      }
      const bool value = s[static_cast<std::size_t>(*act.observe)];
      trace.push_back(fmt::format("{} -> {}", act.label(), value ? "true" : "false"));
      const int child = value ? n.if_true : n.if_false;
      if (child < 0) {
        return fail(fmt::format("node '{}': the plan has no branch for {} = {}", n.id,
                                task_.atom_names[static_cast<std::size_t>(*act.observe)],
                                value ? "true" : "false"));
      }
      node = child;
    }
  }

 private:
  int resolve(int node) {
    int& r = resolved_[static_cast<std::size_t>(node)];
    if (r == -2) {
      const PlanNode& n = plan_.nodes[static_cast<std::size_t>(node)];
      auto a = task_.find_action(n.action, n.args);
      r = a ? static_cast<int>(*a) : -1;
    }
    return r;
  }
  // For an observation node naming an atom rather than a sensing action: that atom, else -1.
  int branch_atom(int node) {
    int& r = atom_of_[static_cast<std::size_t>(node)];
    if (r == -2) {
      const PlanNode& n = plan_.nodes[static_cast<std::size_t>(node)];
      std::string name = "(" + n.action;
      for (const std::string& a : n.args) name += " " + a;
      auto atom = task_.find_atom(name + ")");
      r = atom ? *atom : -1;
    }
    return r;
  }
  static bool touches(const GroundAction& a, int atom) {
    for (const GroundEffect& e : a.effects) {
      for (const auto* list : {&e.add, &e.del}) {
        for (int x : *list) {
          if (x == atom) return true;
        }
      }
    }
    return false;
  }
  // Updates the branch-source claims for action `index` applied in `before` (now `after`);
  // returns a failure reason when a claimed equality does not hold.
  std::optional<std::string> track_sources(std::size_t index, const State& before,
                                           const State& after) {
    const GroundAction& act = task_.actions[index];
    for (std::size_t k = 0; k < options_.branch_sources.size(); ++k) {
      const BranchSource& b = options_.branch_sources[k];
      const auto contains = [&](const std::vector<std::size_t>& v) {
        return std::find(v.begin(), v.end(), index) != v.end();
      };
      if (contains(b.assigners)) {
        claim_[k] = true;
      } else if (contains(b.establishers)) {
        claim_[k] = !before[static_cast<std::size_t>(b.observed)];
      } else if (touches(act, b.observed) || touches(act, b.informed)) {
        claim_[k] = false;
      }
      if (!claim_[k] || !act.observe || *act.observe != b.observed) continue;
      const bool p = after[static_cast<std::size_t>(b.observed)];
      if (p != after[static_cast<std::size_t>(b.informed)]) {
        return fmt::format("observing {} was claimed to tell {}, but they differ",
                           task_.atom_names[static_cast<std::size_t>(b.observed)],
                           task_.atom_names[static_cast<std::size_t>(b.informed)]);
      }
      informed_valid_[static_cast<std::size_t>(b.informed)] = true;
      informed_value_[static_cast<std::size_t>(b.informed)] = p;
    }
    return std::nullopt;
  }
  void forget(int atom) {
    observed_[static_cast<std::size_t>(atom)] = false;
    informed_valid_[static_cast<std::size_t>(atom)] = false;
  }
  void apply(const GroundAction& act, State& s) {
    adds_.clear();
    dels_.clear();
    for (const GroundEffect& e : act.effects) {
      if (!e.condition.holds(s)) continue;  // conditions see the state before the action
      adds_.insert(adds_.end(), e.add.begin(), e.add.end());
      dels_.insert(dels_.end(), e.del.begin(), e.del.end());
    }
    // An observation stays usable for a later branch until the atom's value changes.
    for (int d : dels_) {
      if (s[static_cast<std::size_t>(d)]) forget(d);
      s[static_cast<std::size_t>(d)] = false;
    }
    for (int a : adds_) {
      if (!s[static_cast<std::size_t>(a)]) forget(a);
      s[static_cast<std::size_t>(a)] = true;
    }
    if (act.observe) observed_[static_cast<std::size_t>(*act.observe)] = true;
  }

  const GroundTask& task_;
  const PlanTree& plan_;
  const ValidationOptions& options_;
  std::vector<int> resolved_;         // -2 unresolved, -1 missing, else action index
  std::vector<int> atom_of_;          // -2 unresolved, -1 not an atom, else atom id
  std::vector<bool> observed_;        // atoms observed on this run and unchanged since
  std::vector<bool> informed_valid_;  // atoms told by a linked observation, unchanged since
  std::vector<bool> informed_value_;
  std::vector<bool> claim_;  // per branch source: its equality claim holds now
  std::vector<int> adds_, dels_;
};

}  // namespace

std::string ValidationFailure::to_string() const {
  std::string out = reason + "\n  initially true among the unknown atoms: ";
  if (initial_true.empty()) out += "(none)";
  for (std::size_t i = 0; i < initial_true.size(); ++i) {
    out += (i ? " " : "") + initial_true[i];
  }
  out += "\n  path:";
  if (trace.empty()) out += " (none)";
  for (const std::string& t : trace) out += "\n    " + t;
  return out + "\n";
}

std::expected<ValidationResult, Error> validate(const GroundTask& task, const PlanTree& plan,
                                                const ValidationOptions& options) {
  const int n = static_cast<int>(plan.nodes.size());
  auto bad = [&](int i) { return i < -1 || i >= n; };
  if (bad(plan.root) || (n > 0 && plan.root < 0)) {
    return std::unexpected(
        make_error("<plan>", {}, fmt::format("root {} out of range", plan.root)));
  }
  for (const PlanNode& node : plan.nodes) {
    if (bad(node.next) || bad(node.if_true) || bad(node.if_false)) {
      return std::unexpected(
          make_error("<plan>", {}, fmt::format("node '{}' links to a node out of range", node.id)));
    }
  }
  ValidationResult result;
  Simulator sim(task, plan, options);
  InitialStates states(task);
  auto cancelled = [&] {
    result.cancelled = options.cancel != nullptr && options.cancel->load();
    return result.cancelled;
  };
  const auto outcome = states.enumerate(options.max_enumerated, [&](const State& s) {
    if (cancelled()) return false;
    ++result.states_checked;
    result.failure = sim.run(s);
    return !result.failure.has_value();
  });
  if (result.failure || result.cancelled) return result;
  if (result.states_checked == 0) {
    result.failure = ValidationFailure{"no initial state is consistent with :init", -1, {}, {}};
    return result;
  }
  result.exhaustive = outcome.complete;
  if (!outcome.complete) {
    std::mt19937_64 rng(options.seed);
    for (std::size_t k = 0; k < options.samples; ++k) {
      if (cancelled()) return result;
      auto s = states.sample(rng);
      if (!s) break;
      ++result.states_checked;
      result.failure = sim.run(*s);
      if (result.failure) return result;
    }
  }
  result.valid = true;
  return result;
}

}  // namespace kvp::pddl
