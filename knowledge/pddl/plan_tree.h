#pragma once
/// @file
/// A minimal branching-plan representation, the input of the validator (validator.h).
///
/// Nodes live in one vector and refer to each other by index, so a plan may be a tree or a
/// DAG (shared subplans, as PO-PRP prints them). Three kinds of node:
/// - action: apply the action, continue at `next` (-1: the plan ends here; the goal must hold);
/// - observe: apply a sensing action, then continue at `if_true` or `if_false` according to
///   the sensed atom (-1: the planner claims that outcome cannot happen);
/// - goal: a leaf where the goal must hold.
///
/// @code
///   PlanTree plan;
///   const int goal = plan.add_goal();
///   const int go = plan.add_action("go-through", {"left", "right"}, goal);
///   ...
/// @endcode

#include <string>
#include <vector>

namespace kvp::pddl {

struct PlanNode {
  enum class Kind { kAction, kObserve, kGoal };
  Kind kind = Kind::kGoal;
  std::string action;             ///< Action name (kAction, kObserve), lower case.
  std::vector<std::string> args;  ///< Object names, lower case.
  int next = -1;                  ///< kAction: successor, -1 = end of plan.
  int if_true = -1;               ///< kObserve: successor when the sensed atom is true.
  int if_false = -1;              ///< kObserve: successor when it is false.
  std::string id;                 ///< Name used in messages (the DOT node id when read from DOT).

  /// "(action a1 a2)", or "goal" for a goal leaf.
  [[nodiscard]] std::string label() const;
};

struct PlanTree {
  std::vector<PlanNode> nodes;
  int root = -1;  ///< -1: the empty plan (the goal must hold initially).

  /// Appends a node and returns its index; the first node added becomes the root unless `root`
  /// is set explicitly.
  int add_goal();
  int add_action(std::string name, std::vector<std::string> args, int next = -1);
  int add_observe(std::string name, std::vector<std::string> args, int if_true, int if_false);

  /// Graphviz DOT in the PO-PRP/CPOR form: `nK [label="(a x y)"]`, observation nodes as boxes
  /// with out-edges labelled "true"/"false", goal leaves `label="Goal!"` with `peripheries=2`.
  [[nodiscard]] std::string to_dot() const;
};

}  // namespace kvp::pddl
