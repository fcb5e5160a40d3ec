#pragma once
// kvp-server's YAML configuration (deploy/server.yaml is the demo's):
//
//   dds: {domain_id: 0, config: ""}      # config: Cyclone XML or file:// URI; "" = loopback
//   workers: 2                           # planning threads
//   default_time_limit: 10               # s per planning attempt
//   max_replans: 3
//   instances_kept: 200                  # finished requests late joiners still find (slot_ring.h)
//   finished_kept: 1000                  # finished requests remembered to drop duplicates
//   journal: ""                          # file kept across restarts (journal.h); "": none
//   supervision: {robot_wait: 5, ...}    # agent supervision (shell/supervision_config.h)
//   world_sources: [simulator]
//   robots: [robotino1]
//   domains:
//     - name: mobile_manipulation
//       file: domains/mobile_manipulation.kvp    # relative to the configuration file
//       roles: {moveCloseTo: base, pickUp: arm, putDown: arm, perceive: base}
//       geometry: {robot: models/katana_robotino.urdf}   # externs by the geometric oracle
//       standing_problem: domains/problems/stacking-03.kvp  # what goal-only requests plan from
//       world_facts: {object_at: on, within: 0.15}  # world state -> knowledge (core/world_facts.h)

#include <expected>
#include <string>

#include "server/core/planning_core.h"
#include "server/shell/server.h"

namespace kvp::server {

struct FullConfig {
  ServerConfig server;
  core::CoreConfig core;
};

/// Reads and checks a configuration file strictly: an unknown key or a value of the wrong type
/// is an error "FILE:LINE:COLUMN: ..." (unknown keys with the closest allowed key and the list;
/// the allowed keys of each section are one table in config.cc).
std::expected<FullConfig, std::string> load_config(const std::string& path);

}  // namespace kvp::server
