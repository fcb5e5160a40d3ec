#pragma once
// The `supervision:` section of server.yaml: how the server watches agents and retries.
//
//   supervision:
//     robot_wait: 5          # s a request waits for its robot's agents to be discovered
//     agent_stale_after: 2   # s without a heartbeat before an agent counts as lost
//     lost_agent_wait: 1     # s a step whose agent was lost waits for the agent to return
//     ack_timeout: 1         # s without STEP_ACCEPTED before a command is re-sent
//     max_resends: 5         # re-sends before the server asks whether the command arrived
//     query_period: 1        # s between queries for a result not yet received
//     idle_grace: 1          # s an agent may report not running our step before a query
//     stop_timeout: 3        # s to wait for an agent to confirm a stop
//     replan_backoff: 0.5    # s before the first replanning, doubled for each next one
//
// Every value is in seconds (max_resends a count) and must be positive. The liveliness lease
// is the agents' (kvp-agent --liveliness-lease); keep agent_stale_after above a few heartbeat
// periods and the lease. On a loaded machine (a CPU hog beside the server) raise
// agent_stale_after and the agents' lease together (server/README.md, "Supervision settings").

#include <expected>
#include <string>

#include <yaml-cpp/yaml.h>

#include "server/engine/engine.h"

namespace kvp::server {

/// The keys the section accepts, for error messages.
inline constexpr const char* kSupervisionKeys =
    "robot_wait, agent_stale_after, lost_agent_wait, ack_timeout, max_resends, query_period, "
    "idle_grace, stop_timeout, replan_backoff";

/// Reads `node` into `config`; an error names the file, line and column and the key.
std::expected<void, std::string> parse_supervision(const YAML::Node& node, const std::string& path,
                                                   EngineConfig& config);

}  // namespace kvp::server
