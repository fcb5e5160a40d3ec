#pragma once
// Renderings of a plan tree (msg::Plan, the flat tree of idl/README.md "Plans on the wire"):
// an indented text tree with branch labels, JSON and Graphviz DOT (images of it:
// render_image.h). Pure functions of their input; thread-safe.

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

/// "action", "sensing", "branch" or "goal": what a node is in the pictures (render_dot's
/// kvp-<kind> class) and in kvp-web's plan JSON. A branching action of an older producer is a
/// "branch".
const char* node_kind_name(const msg::PlanNode& node);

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

/// Graphviz DOT of the plan tree (the PO-PRP / CPOR shape: actions in sequence, branching
/// nodes deciding on the sensed formula, edges labelled with their outcome, goals doubled):
///   digraph plan {
///     graph [label="request r1, revision 2", ...];
///     0 [id="r2-s100", class="kvp-node kvp-action", label="r2:100  move robot1 hall kitchen\n
///        robot1/base"];
///     1 [id="r2-s101", class="kvp-node kvp-sensing", label="r2:101  sense-spillable cup1\n
///        robot1/force_sensor\nsenses spillable(cup1)", peripheries=2, ...];
///     2 [id="r2-s102", class="kvp-node kvp-branch", label="r2:102  spillable(cup1)?",
///        shape=diamond, ...];
///     3 [id="r2-s103", class="kvp-node kvp-goal", label="r2:103  Goal!", peripheries=2];
///     0 -> 1 [id="r2-e100-101", class="kvp-edge"];
///     2 -> 3 [id="r2-e102-103", class="kvp-edge", label="true"];
///   }
/// DOT node names are indices into plan.nodes. Every label starts with the step's reference
/// "r<revision>:<step_id>" (what errors and logs name); actions show robot/role on the second
/// line and sensing steps what they sense (plans of more than 500 nodes: all on one line,
/// "r1:14  lift c3 source  (lwr1/force_sensor)  senses isSpillable(c3)", which halves the text
/// a browser lays out). The `id` attributes become the SVG element ids
/// (r<rev>-s<step>, r<rev>-e<from>-<to>, "-2", "-3"... for parallel edges) and `class` their
/// classes, so a page can restyle a step without laying the graph out again. Straight runs of
/// more than 6 steps are folded into rows of 4 (read left to right, then down).
///
/// With `status`, the steps of this revision it reports are marked: class kvp-executed (green
/// fill) for steps done, branches decided and goals reached, kvp-current (orange, thick) for
/// the step running, kvp-failed (red) for a failed one; edges along the executed path get
/// kvp-taken (thick, green). A plan step the dispatcher gave a robot shows the robot that ran
/// it. `status` may be of another revision: then nothing is marked.
std::string render_dot(const msg::Plan& plan, const msg::ExecutionStatus* status = nullptr);

// Images of this graph (SVG, PNG) through Graphviz's library: client/render_image.h.

}  // namespace kvp::client
