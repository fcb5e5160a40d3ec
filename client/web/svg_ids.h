#pragma once
// The SVG contract the page is written against (client/README.md, "kvp-web"): every plan node
// of revision R is an element `id="r<R>-s<step_id>"` with classes `kvp-node` and one of
// `kvp-action kvp-sensing kvp-branch kvp-goal`; every edge `id="r<R>-e<from_step>-<to_step>"`
// with class `kvp-edge`. The page highlights by toggling classes on those ids.
//
// render_dot will write these attributes itself (the lead's change); until then Graphviz names
// nodes "node1".. with the DOT node (the plan index) as <title>, and this rewrites those ids.
// An SVG that already has `kvp-node` is returned unchanged. Pure function; thread-safe.

#include <string>

#include "idl/msg/types.h"

namespace kvp::client::web {

/// `svg` is Graphviz's SVG of render_dot(plan) for `plan` (node i of the DOT is plan.nodes[i]).
std::string with_contract_ids(const std::string& svg, const msg::Plan& plan);

/// Graphviz's SVG without its XML comments and <title> elements (a comment and a title per node
/// and edge, naming DOT ids the page never shows): about a quarter fewer DOM nodes for the
/// browser to parse and style on a plan of thousands of steps.
std::string compact_svg(const std::string& svg);

/// "action", "sensing", "branch" or "goal": the kvp-* class of a node.
const char* node_kind_class(const msg::PlanNode& node);

}  // namespace kvp::client::web
