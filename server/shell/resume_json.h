#pragma once
// JSON forms of what the journal keeps so that a restarted server can resume a request: the
// request itself and the resumable part of its status (idl/README.md, "Standby servers").
// Readers throw nlohmann::json::exception (or std::out_of_range) on a malformed object; the
// journal skips such a line.

#include <nlohmann/json.hpp>

#include "idl/msg/types.h"

namespace kvp::server {

nlohmann::json request_to_json(const msg::PlanRequest& r);
msg::PlanRequest request_from_json(const nlohmann::json& j);

/// The status without its stamp, progress and node list: what resuming needs (revision, state,
/// slot, robot, executed steps, command in flight, effects, replans left, branches).
nlohmann::json resumable_to_json(const msg::ExecutionStatus& s);
msg::ExecutionStatus resumable_from_json(const nlohmann::json& j);

}  // namespace kvp::server
