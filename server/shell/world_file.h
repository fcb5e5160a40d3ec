#pragma once
// A world file for planning with geometry (kvp-plan --world): the `locations:` of a scenario
// file (deploy/scenarios/*.yaml, format drivers/README.md), read as the stacking world's
// location poses:
//
//   locations:
//     - {name: s_b1, pose: [1.0, 1.0, 0.125]}             # block centre, world frame, m
//     - {name: p_b1, pose: [1.0, -0.30, 0.125], yaw: 0.0}  # approach direction, rad
//
// Other keys (objects, robots, actions, faults) are the simulator's and are ignored here.

#include <expected>
#include <map>
#include <string>

#include "server/core/geometric_world.h"

namespace kvp::server {

/// Errors name the file, line and column of the offending entry.
std::expected<std::map<std::string, core::LocationInfo>, std::string> load_world_locations(
    const std::string& path);

}  // namespace kvp::server
