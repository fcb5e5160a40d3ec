#pragma once
// Renderings of a plan tree (msg::Plan, the flat tree of idl/README.md "Plans on the wire"):
// an indented text tree with branch labels, JSON, Graphviz DOT in the PO-PRP / CPOR form, and
// SVG through Graphviz's `dot`. Pure functions of their input (render_svg runs a process);
// thread-safe.

#include <string>

#include <nlohmann/json.hpp>

#include "client/error.h"
#include "idl/msg/types.h"

namespace kvp::client {

/// The label of a node in DOT: "action arg1 arg2" for an action, the sensed formula for a
/// branch node (e.g. "spillable(cup1)"), "Goal!" for a goal.
std::string node_label(const msg::PlanNode& node);

/// One line of text about a node of plan revision `revision`: "[r2:3] action args
/// (robot/role)  senses f(a)", "[r2:3] branch on f(a)" or "[r2:3] Goal!". Step ids are only
/// unique within a revision, so they are always shown with it.
std::string node_text(const msg::PlanNode& node, uint32_t revision);

/// True for a node whose edges are chosen by an outcome: a NODE_BRANCH, or (older producers)
/// an action with several or outcome-labelled edges.
bool is_branching(const msg::PlanNode& node);

/// The facts the world state replaced, one line each ("  on(c2, ?): problem source, world
/// target") under a header saying how many; "" when none.
std::string render_world_overrides(const msg::Plan& plan);

/// An indented tree: one line per node (node_text), straight chains at one indentation, each
/// branch's edges introduced by their outcome label ("true:", "false:", a constant) and
/// indented. A node reached twice is printed once, then referred to ("-> [step]"). Starts with
/// a header line naming request, revision and status.
std::string render_text(const msg::Plan& plan);

/// Everything in the plan, motions included, as a kvp-plan-1 document
/// (idl/schema/kvp-plan-1.schema.json; enumerations by name, see names.h); with `status`, where
/// its execution stands (steps executed, branches taken, each named "r<revision>:<step>").
nlohmann::json plan_to_json(const msg::Plan& plan, const msg::ExecutionStatus* status = nullptr,
                            const std::string& producer = "kvp");
/// The plan of a kvp-plan-1 document; kInvalidArgument names the first bad field.
Result<msg::Plan> plan_from_json(const nlohmann::json& json);

/// Graphviz DOT, PO-PRP / CPOR form:
///   digraph plan {
///     0 [label="move robot1 hall kitchen"];
///     1 [label="sense-spillable robot1 cup1"];
///     2 [label="spillable(cup1)", shape=box];
///     3 [label="Goal!", peripheries=2];
///     0 -> 1;
///     1 -> 2;
///     2 -> 3 [label="true"];
///   }
/// Node ids are indices into plan.nodes; branching nodes are boxes labelled with the sensed
/// formula they decide on (as knowledge/'s to_dot writes them); edges of a branching node are
/// labelled with their outcome; goal leaves are labelled "Goal!" with peripheries=2.
std::string render_dot(const msg::Plan& plan);

/// SVG of render_dot's graph, made by running `<dot_program> -Tsvg` (found on PATH when it has
/// no slash). kTool with an install hint when Graphviz is missing or fails.
Result<std::string> render_svg(const msg::Plan& plan, const std::string& dot_program = "dot");

}  // namespace kvp::client
