#include "knowledge/validator.h"

#include <fmt/format.h>

#include <unordered_set>

#include "knowledge/semantics.h"

namespace kvp::knowledge {
namespace {

struct Visit {
  int node;
  KnowledgeState state;
  int depth;                     // steps executed on this path
  std::vector<std::string> way;  // branch outcomes taken
};

struct VisitKey {
  int node;
  KnowledgeState state;
  friend bool operator==(const VisitKey&, const VisitKey&) = default;
};
struct VisitHash {
  size_t operator()(const VisitKey& k) const {
    return k.state.hash() ^ (static_cast<size_t>(k.node) * 0x9e3779b97f4a7c15ull);
  }
};

std::string where(const std::vector<std::string>& way) {
  if (way.empty()) return "";
  std::string s = " [";
  for (size_t i = 0; i < way.size(); ++i) s += (i ? ", " : "") + way[i];
  return s + "]";
}

}  // namespace

ValidationResult validate(const Task& task, const PlanTree& plan, ExternOracle& oracle,
                          const ValidatorOptions& options) {
  ValidationResult r;
  if (plan.empty()) {
    r.message = "empty plan";
    return r;
  }
  ExternCache cache(task, oracle);
  const auto& nodes = plan.nodes();
  auto fail = [&](int node, std::string msg) {
    r.ok = false;
    r.failing_node = node;
    r.message = std::move(msg);
    return r;
  };
  std::unordered_set<VisitKey, VisitHash> done;
  std::vector<Visit> stack{
      {plan.root(), options.start != nullptr ? *options.start : task.initial_state(), 0, {}}};
  while (!stack.empty()) {
    Visit v = std::move(stack.back());
    stack.pop_back();
    while (true) {
      if (v.node < 0 || v.node >= static_cast<int>(nodes.size()))
        return fail(v.node, fmt::format("dangling node reference{}", where(v.way)));
      if (!done.insert(VisitKey{v.node, v.state}).second) break;  // validated from here before
      if (++r.steps > options.max_steps) return fail(v.node, "validation step limit reached");
      const PlanNode& n = nodes[v.node];
      if (n.kind == PlanNode::Kind::kGoal) {
        if (!goal_holds(task, v.state, &cache)) {
          for (const auto& c : task.goal())
            if (!holds(task, c, v.state, &cache))
              return fail(v.node, fmt::format("goal leaf after {} steps{}: {} does not hold",
                                              v.depth, where(v.way), task.condition_name(c)));
          return fail(v.node, fmt::format("goal leaf after {} steps{}: a forallK goal does not "
                                          "hold",
                                          v.depth, where(v.way)));
        }
        ++r.paths;
        break;
      }
      if (n.kind == PlanNode::Kind::kStep) {
        if (n.action < 0 || n.action >= static_cast<ActionId>(task.actions().size()))
          return fail(v.node, "step with an unknown action");
        if (auto why = why_not_applicable(task, n.action, v.state, &cache))
          return fail(v.node, fmt::format("step {} {}{}: {}", v.depth + 1,
                                          task.action_name(n.action), where(v.way), *why));
        v.state = apply(task, n.action, v.state, &cache);
        ++v.depth;
        v.node = n.next;
        continue;
      }
      // Branch: the atom's value must be known at run time (Kw); every possible outcome
      // needs a child.
      if (n.atom < 0 || n.atom >= task.num_atoms())
        return fail(v.node, "branch on an unknown atom");
      Truth t = v.state.kf(n.atom);
      if (t == Truth::kUnknown && !v.state.kw(n.atom))
        return fail(v.node, fmt::format("branch on {} after {} steps{}: Kw({}) does not hold",
                                        task.atom_name(n.atom), v.depth, where(v.way),
                                        task.atom_name(n.atom)));
      bool pushed_first = false;
      Visit first;
      for (bool value : {true, false}) {
        if (t != Truth::kUnknown && (t == Truth::kTrue) != value) continue;
        std::optional<KnowledgeState> child =
            t == Truth::kUnknown ? branch(task, v.state, n.atom, value) : v.state;
        if (!child) continue;  // outcome impossible (Kx)
        int c = value ? n.if_true : n.if_false;
        std::vector<std::string> way = v.way;
        way.push_back(fmt::format("{}={}", task.atom_name(n.atom), value ? "true" : "false"));
        if (c < 0)
          return fail(v.node,
                      fmt::format("branch on {}{}: no plan for outcome {}", task.atom_name(n.atom),
                                  where(v.way), value ? "true" : "false"));
        Visit next{c, std::move(*child), v.depth, std::move(way)};
        if (!pushed_first) {
          first = std::move(next);
          pushed_first = true;
        } else {
          stack.push_back(std::move(next));
        }
      }
      if (!pushed_first) return fail(v.node, "branch with no possible outcome");
      v = std::move(first);
    }
  }
  r.ok = true;
  return r;
}

}  // namespace kvp::knowledge
