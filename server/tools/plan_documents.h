#pragma once
// kvp-plan's JSON: its plans (KVP or PDDL) as kvp-plan-1 documents (idl/schema/plan_json.h),
// the one plan form every KVP producer writes. knowledge/ knows no idl/, so the conversion from
// its plan trees to the wire's flat tree lives here, beside the tool that prints them.

#include <nlohmann/json.hpp>

#include "idl/schema/plan_json.h"
#include "knowledge/error.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/planner.h"
#include "knowledge/task.h"

namespace kvp::server::tools {

/// A KVP plan result (the plan's tree when solved, in the wire's form: node order children
/// after parents, step ids 1.., motions from the geometric payloads), revision 0, no request
/// id. `details`: the planner's status and statistics (and what the caller adds).
schema::PlanDocument kvp_document(const knowledge::Task& task, const knowledge::PlanResult& r);

/// A PDDL solution: branch (observe) nodes become NODE_BRANCH on the atom, a path's end a goal
/// leaf; `details` holds the front end's figures (status, notes, times, task, search, size,
/// validation).
schema::PlanDocument pddl_document(const pddl::PddlSolution& s);

/// An input that could not be read: PLAN_INVALID with the located error.
schema::PlanDocument input_error_document(const std::string& file, int line, int column,
                                          const std::string& message, const std::string& reason);

}  // namespace kvp::server::tools
