// Loading robot models from URDF (parsed with urdfdom) plus KVP's sidecar YAML.
//
// The sidecar `<stem>.kvp.yaml` beside `<stem>.urdf` holds what URDF cannot say: acceleration
// limits (in the spirit of MoveIt's joint_limits.yaml), named chains, the mobile base link and
// link pairs never checked for self-collision:
//
//   joint_limits:
//     katana_motor1_pan_joint: {max_acceleration: 2.0}
//   chains:
//     arm: {base: katana_base_link, tip: katana_gripper_tool_frame}
//   mobile_base: base_link
//   disable_collisions:
//     - [katana_r_finger_link, katana_l_finger_link]
//
// Errors name the element: a joint whose parent or child link is missing, a mesh file that does
// not exist, limits that are not finite or have lower > upper or a velocity <= 0, a sidecar entry
// naming an unknown joint or link.
//
// Thread safety: the functions may be called from several threads; urdfdom reports parse errors
// through console_bridge's process-wide output handler, which these functions swap under a
// mutex while parsing (other console_bridge users in the process are briefly redirected).
#pragma once

#include <filesystem>
#include <string_view>

#include "geometry/error.h"
#include "geometry/motion/robot_model.h"

namespace kvp::geometry {

/// Reads `urdf_path` and, when it exists, `<stem>.kvp.yaml` beside it. Relative mesh paths are
/// resolved against the URDF's folder; `package://` URIs are rejected (there is no ROS here).
Result<RobotModel> load_robot_model(const std::filesystem::path& urdf_path);

/// Parses URDF text; mesh paths are resolved against `base_dir`. `sidecar_yaml` may be empty;
/// it is read strictly (unknown keys and wrong types are errors "ORIGIN:LINE:COLUMN: ..." with
/// the allowed keys), `sidecar_origin` naming it in those errors.
Result<RobotModel> parse_robot_model(std::string_view urdf_xml,
                                     const std::filesystem::path& base_dir,
                                     std::string_view sidecar_yaml = {},
                                     std::string_view sidecar_origin = "sidecar");

}  // namespace kvp::geometry
