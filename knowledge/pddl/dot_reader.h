#pragma once
/// @file
/// Reads a branching plan printed as Graphviz DOT in the PO-PRP / CPOR form into a PlanTree.
///
/// Accepted: `digraph [name] { ... }` with node statements `ID [label="...", shape=...,
/// peripheries=...]`, edge statements `A -> B [label="..."]` (chains allowed), `node`/`edge`/
/// `graph` default attributes, graph attributes `a=b`, `//`, `/* */` and `#` comments, and
/// subgraph braces (their contents are read as if flat). Node kinds:
/// - goal leaf: label "Goal!" (or "goal") or `peripheries=2`;
/// - observation: `shape=box` (also rect/rectangle/square); exactly one or two out-edges,
///   whose labels say which outcome they follow: true/t/yes/1/+ or false/f/no/0/-; a label
///   starting with not/!/~/¬ is the false outcome and any other label the true one;
///   the box's label names the sensing action (PO-PRP) or the sensed atom (knowledge layer);
/// - action: anything else, at most one out-edge.
/// A label is an action with arguments: parentheses and commas are
/// handled as `(name a b)`, `name(a,b)` or `name a b`; case is folded. The root is the only
/// node without in-edges.

#include <expected>
#include <string>
#include <string_view>

#include "knowledge/pddl/error.h"
#include "knowledge/pddl/plan_tree.h"

namespace kvp::pddl {

/// Parses DOT text. @param file name used in error messages.
[[nodiscard]] std::expected<PlanTree, Error> read_dot_plan(std::string_view text,
                                                           const std::string& file);

}  // namespace kvp::pddl
