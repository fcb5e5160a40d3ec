#pragma once
/// @file
/// Contingent plans: steps, branch nodes (one child per sensing outcome) and goal leaves.
///
/// A PlanTree is stored as a DAG: identical sub-plans (e.g. the rest of the plan after a
/// branch whose outcome no later step depends on) are one node referenced by several parents.
/// Printed forms unfold nothing: text names shared nodes, DOT draws the DAG. (The JSON form is
/// the wire's plan schema, idl/schema/, written above this layer: server/tools/plan_documents.h.)
/// The size of the unfolded tree (what executing every branch would traverse) is reported by
/// tree_size().
///
/// DOT follows PO-PRP and CPOR: `N [label="action"]`, branch (observation) nodes as boxes, goal
/// leaves `Goal!` with `peripheries=2`, outcome labels on the edges out of a branch node.

#include <cstdint>
#include <string>
#include <vector>

#include "knowledge/task.h"

namespace kvp::knowledge {

struct PlanNode {
  enum class Kind : uint8_t { kStep, kBranch, kGoal };
  Kind kind = Kind::kGoal;
  ActionId action = -1;               ///< kStep
  std::vector<std::string> payloads;  ///< kStep: payloads of its extern* preconditions
  int next = -1;                      ///< kStep: the following node
  AtomId atom = -1;                   ///< kBranch: the atom whose run-time value selects a child
  int if_true = -1;                   ///< kBranch: child when the atom is observed true
  int if_false = -1;                  ///< kBranch: child when false (-1: outcome impossible)
};

struct TreeSize {
  double steps = 0;     ///< step nodes over all paths of the unfolded tree
  double branches = 0;  ///< branch nodes of the unfolded tree
  double leaves = 0;    ///< goal leaves of the unfolded tree
  long stored_nodes = 0;
  long stored_steps = 0;
  long stored_branches = 0;
  int max_depth_steps = 0;  ///< most steps on one root-to-leaf path
};

class PlanTree {
 public:
  int add(PlanNode n) {
    nodes_.push_back(std::move(n));
    return static_cast<int>(nodes_.size()) - 1;
  }
  const std::vector<PlanNode>& nodes() const { return nodes_; }
  std::vector<PlanNode>& mutable_nodes() { return nodes_; }
  int root() const { return root_; }
  void set_root(int r) { root_ = r; }
  bool empty() const { return root_ < 0; }

  TreeSize tree_size() const;
  /// Steps of the first path (all branches taken "true"): the linear plan when no branch exists.
  std::vector<ActionId> first_path() const;

 private:
  std::vector<PlanNode> nodes_;
  int root_ = -1;
};

/// Numbered steps, indented per branch; a node reached a second time is printed as
/// `-> see N` (N its label).
std::string to_text(const Task& task, const PlanTree& plan);
std::string to_dot(const Task& task, const PlanTree& plan);

/// JSON string literal (quotes included).
std::string json_quote(const std::string& s);

}  // namespace kvp::knowledge
