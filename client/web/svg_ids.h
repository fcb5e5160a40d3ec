#pragma once
// The SVG contract the page is written against (client/README.md, "kvp-web"): every plan node
// of revision R is an element `id="r<R>-s<step_id>"` with classes `kvp-node` and one of
// `kvp-action kvp-sensing kvp-branch kvp-goal`; every edge `id="r<R>-e<from_step>-<to_step>"`
// with class `kvp-edge`. The page highlights by toggling classes on those ids.
//
// render_dot writes these attributes (client/render.h) and Graphviz copies them into the SVG;
// compact_svg makes that SVG smaller for the page. Pure functions; thread-safe.

#include <optional>
#include <string>

namespace kvp::client::web {

/// Graphviz's SVG without its XML comments and <title> elements (a comment and a title per node
/// and edge, naming DOT ids the page never shows): about a quarter fewer DOM nodes for the
/// browser to parse and style on a plan of thousands of steps); "&#45;" written as '-'; then
/// inherit_text_style and rounded_boxes_as_rects.
std::string compact_svg(const std::string& svg);

/// Each node's rounded box (Graphviz draws style=rounded as a <path> of 25 points, ~330 bytes)
/// as the <rect rx> it is, same fill, stroke, bounds and corner radius: the browser parses and
/// lays out a rect in about half the time of such a path (a 2000-step plan: tests/bench/
/// README.md, "web"). Edges and any other path are kept as they are.
std::string rounded_boxes_as_rects(const std::string& svg);

/// The font family of the first <text> and text-anchor="middle" set once on the <svg> root
/// (an inline style, so the SVG stays right on its own, e.g. downloaded) instead of on every
/// <text>: Graphviz repeats both on each of the two labels of every node, 12 % of a
/// 2000-step plan's SVG (tests/bench/README.md, "web").
std::string inherit_text_style(const std::string& svg);

}  // namespace kvp::client::web
