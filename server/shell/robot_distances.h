#pragma once
// Fleet dispatch's distance term (server/engine/dispatch.h, cost 3): how far each robot's base
// is from the task's objects in the latest world state. Pure; thread-safe.

#include <map>
#include <string>
#include <vector>

#include "server/shell/planner.h"

namespace kvp::server {

/// Per robot of `robots`, the planar distance (m, world frame x/y) from its base to the nearest
/// object named in `task_names`. Where several world sources report the same robot or object,
/// the newest stamp wins. Robots the world does not place, and every robot when no named object
/// is placed, are left out (dispatch ranks them after those with a distance).
std::map<std::string, double> robot_distances(const WorldView& world,
                                              const std::vector<std::string>& robots,
                                              const std::vector<std::string>& task_names);

}  // namespace kvp::server
