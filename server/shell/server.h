#pragma once
// kvp-server's DDS shell, usable in-process: subscribes to world state, plan requests, cancels,
// step results and agent status; publishes plans, step commands and execution status. Planning
// runs on a worker pool; one I/O thread owns the readers, the writers and the execution engine.
// Several servers may share a domain: one is active, the others are hot standbys that follow
// its statuses and take over its requests when it is gone (leadership.h, server/README.md).
// A server writes no command, plan or status before it is the active one.
//
//   auto server = kvp::server::Server::create(config, planner);
//   if (!server) return fail(server.error().message);
//   (*server)->start();
//   ...
//   (*server)->stop();  // active requests end ABORTED; returns when the threads have joined
//
// Thread safety: create/start/stop from one thread; counters from any thread.

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "idl/dds/error.h"
#include "idl/dds/participant.h"
#include "server/engine/engine.h"
#include "server/shell/leadership.h"
#include "server/shell/planner.h"

namespace kvp::server {

struct ServerConfig {
  dds::DomainConfig dds;
  size_t workers = 2;  ///< planning threads
  EngineConfig engine;
  std::vector<std::string> world_sources = {"simulator"};  ///< WorldState sources planned from
  std::vector<std::string> robots;  ///< robots expected (others when they appear)
  double tick_period = 0.05;        ///< s between engine clock ticks
  /// Finished requests whose plan and status late joiners still find on the wire: at least
  /// this many; the slots they hold are then reused (slot_ring.h).
  size_t instances_kept = 200;
  /// The journal file (server/shell/journal.h); empty: none, a restart forgets everything.
  std::string journal;
  /// Several servers on one domain: one active, the others hot standbys (leadership.h).
  StandbyConfig standby;
};

struct ServerCounters {
  std::atomic<uint64_t> requests{0};
  std::atomic<uint64_t> rejected_requests{0};
  std::atomic<uint64_t> plans{0};
  std::atomic<uint64_t> commands{0};
  std::atomic<uint64_t> rejected_world_states{0};
  std::atomic<uint64_t> slots{0};        ///< plan/status instance keys handed out (slot_ring.h)
  std::atomic<uint64_t> recovered{0};    ///< finished requests read back from the journal
  std::atomic<uint64_t> interrupted{0};  ///< requests the journal shows running: resumed
  std::atomic<uint64_t> resumed{0};      ///< requests resumed (journal or takeover)
  std::atomic<uint64_t> takeovers{0};    ///< times this run became the active server
  std::atomic<bool> active{false};       ///< whether this run is the active server now
};

class Server {
 public:
  static dds::Result<std::unique_ptr<Server>> create(ServerConfig config,
                                                     std::shared_ptr<Planner> planner);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  void start();
  void stop();
  bool running() const { return running_.load(); }
  const ServerCounters& counters() const { return counters_; }
  /// Fault injection (tests): this server's domain stops receiving (`deaf`) and/or sending
  /// (`mute`) for `seconds` (Cyclone's dds_domain_set_deafmute).
  void set_deafmute(bool deaf, bool mute, double seconds);

 private:
  struct Impl;
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::jthread io_;
  std::atomic<bool> running_{false};
  ServerCounters counters_;
};

}  // namespace kvp::server
