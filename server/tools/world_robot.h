#pragma once
// The first robot of a world file (a scenario's `robots:`, format drivers/README.md): where the
// picture of `kvp-plan --gltf --world FILE` puts the robot.
//
//   robots:
//     - id: robotino1
//       base_pose: [0.0, -1.5, 0.0]          # x, y (m), theta (rad)
//       joints: {katana_motor2_lift_joint: 2.0}
//
// Only these three keys are read; the simulator checks the file strictly (drivers/sim).

#include <expected>
#include <optional>
#include <string>

#include "server/core/swept_export.h"

namespace kvp::server::tools {

/// std::nullopt when the file lists no robots. Errors name the file, line and column.
std::expected<std::optional<core::RobotPlacement>, std::string> load_world_robot(
    const std::string& path);

}  // namespace kvp::server::tools
