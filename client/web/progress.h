#pragma once
// The progress a request's status implies when the status itself says 0 for a finished
// request: a server that replayed its journal after a restart republishes a finished request's
// final status without its plan, so the engine computes no progress for it, and a kvp-web that
// started after the request ended knows it only from that status.
//
//   SUCCEEDED                -> 1 (every step of the path it took is done)
//   other terminal states    -> done steps / (done steps + steps left from where it stopped),
//                               the engine's own measure (idl/msg/plan_depth.h), when
//                               the plan of the status's revision is held; else the plan nodes
//                               the status lists as done over those it lists; else 0
//   a reported progress > 0, or a live request: the reported progress
//
// Pure functions, no state: thread-safe.

#include "idl/msg/types.h"

namespace kvp::client::web {

/// `plan`: the stored plan of status.revision, or null when not held.
float implied_progress(const msg::ExecutionStatus& status, const msg::Plan* plan);

}  // namespace kvp::client::web
