#pragma once
// From the planner's plan DAG to the core's flat plan: nodes in topological order (children
// after parents), action nodes with their agent role and what they sense, branch nodes with one
// edge per outcome, goal leaves.

#include <map>
#include <string>
#include <vector>

#include "knowledge/plan_tree.h"
#include "knowledge/task.h"
#include "server/core/types.h"

namespace kvp::server::core {

/// `roles` maps action names to agents (an unmapped action gets Role::kNone).
std::vector<Node> export_plan(const knowledge::Task& task, const knowledge::PlanTree& plan,
                              const std::map<std::string, Role>& roles);

}  // namespace kvp::server::core
