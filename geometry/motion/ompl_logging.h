// OMPL's console messages through spdlog.
//
// OMPL writes through one process-wide ompl::msg::OutputHandler (by default to stderr, at
// LOG_INFO: "No planner specified. Using default.", "RRTConnect: Starting planning with ...").
// route_ompl_messages() replaces it with a handler that forwards every message to spdlog's
// default logger: OMPL's debug and info messages at debug, its warnings at warn, its errors at
// error, each prefixed "ompl:". A server log at info therefore has no OMPL lines unless OMPL
// warns.
//
// The planners (plan_arm_path, plan_base_path) call it on every plan, so an application needs
// to do nothing; the call also sets OMPL's own level from spdlog's current level, so OMPL does
// not format messages that spdlog would drop.
//
// Thread safety: safe to call from any thread at any time (the installation happens once; OMPL
// serialises its handler calls with its own mutex; spdlog's default logger is thread-safe).
#pragma once

namespace kvp::geometry {

/// Installs the spdlog forwarding handler once per process and sets OMPL's level to follow
/// spdlog's default logger (debug when spdlog logs debug, else warnings).
void route_ompl_messages();

}  // namespace kvp::geometry
