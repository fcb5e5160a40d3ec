#pragma once
// One frame of the live monitor (`kvp monitor`): a header with the request's state, revision,
// progress bar and reason, then the plan tree with each node's execution state, the current
// step(s) highlighted, and the branch taken at each sensing node. Pure function; thread-safe.
//
//   request r1   executing   revision 1   [##########----------]  50%
//   [x] [100] move robot1 hall kitchen  (robot1/base)
//   [x] [101] sense-spillable robot1 cup1  (robot1/force_sensor)  senses spillable(cup1)
//   [x] [102] branch on spillable(cup1)
//         true: (taken)
//   [>]     [103] pour-carefully cup1  (robot1/arm)  <== current
//   [ ]     [104] Goal!
//         false:
//   [-]     [105] pour cup1  (robot1/arm)
//   [-]     [106] Goal!
//
// Nodes of a branch not taken show as skipped even when the server left them pending.

#include <string>

#include "idl/msg/types.h"

namespace kvp::client {

struct MonitorStyle {
  bool color = false;       // ANSI: current step in reverse video, failures red, done green
  int progress_width = 20;  // characters of the progress bar
};

/// `plan` and `status` may be null when not (yet) known.
std::string render_monitor_frame(const std::string& request_id, const msg::Plan* plan,
                                 const msg::ExecutionStatus* status, const MonitorStyle& style);

/// The marker of a node state: "[ ]", "[>]", "[x]", "[!]", "[-]".
const char* node_marker(msg::NodeState state);

}  // namespace kvp::client
