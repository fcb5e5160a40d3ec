#pragma once
// How much of a plan is left from a node: the measure behind ExecutionStatus_.progress (done
// steps over done steps plus what is left), shared by the server that publishes it and the
// monitors that must infer it when a status carries none.

#include <cstddef>

#include "idl/msg/types.h"

namespace kvp::msg {

/// Action steps on the longest way from `node` to a leaf, `node` included. Nodes are indexed
/// parent before child (idl/README.md, "Plans"); an edge that breaks that order or points
/// outside the plan is ignored. 0 when `node` is out of range. Pure; thread-safe.
int remaining_depth(const Plan& plan, size_t node);

}  // namespace kvp::msg
