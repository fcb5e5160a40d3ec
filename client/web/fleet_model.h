#pragma once
// What kvp-web knows about a fleet: a bounded, in-memory model fed with the samples a
// monitor-only DDS participant takes (dds_monitor.h) and read as JSON by the HTTP side
// (http_server.h). No DDS here, so tests drive it with plain values.
//
//   FleetModel model;
//   model.on_status(status);                     // ExecutionStatus_ of any request
//   model.on_plan(plan);                         // each revision's Plan_
//   model.on_agent(heartbeat, /*alive=*/true);   // AgentStatus_ per (robot, role)
//   auto seen = model.version();
//   auto changes = model.wait_changes(seen, 15s); // what changed since `seen` (SSE)
//
// Bounds (ModelLimits): requests (finished ones forgotten first, oldest first), revisions kept
// per request, plans kept (only the newest requests keep their plans), agents and servers (the
// longest-gone first). Motions are stripped from stored plans (the page never shows them).
// Thread safety: every method may be called from any thread (one mutex).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/web/plan_hash.h"
#include "idl/msg/types.h"

namespace kvp::client::web {

struct ModelLimits {
  size_t max_requests = 1024;
  size_t max_revisions = 16;            // plan revisions kept per request (the newest)
  size_t max_requests_with_plans = 64;  // requests whose plans are kept (the newest by stamp)
  size_t max_agents = 1024;
  size_t max_servers = 64;
  size_t max_changes = 4096;  // change log entries kept for wait_changes()
};

/// One change, as the event stream reports it: kind "fleet", "request" (id set) or "plan" (id,
/// revision and the plan's content hash set: a revision republished with other content, e.g.
/// its robots filled in by dispatch, is a new picture under the same revision number).
struct Change {
  uint64_t seq = 0;
  std::string kind;
  std::string id;
  uint32_t revision = 0;
  uint64_t hash = 0;
};

/// Changes since a version; `reset` when the log no longer reaches back that far (the page
/// then reloads everything).
struct Changes {
  uint64_t version = 0;
  bool reset = false;
  std::vector<Change> changes;
};

class FleetModel {
 public:
  explicit FleetModel(ModelLimits limits = {});

  /// A heartbeat (alive) or the loss of an agent's liveliness / its disposal (alive false; only
  /// robot_id and role need be set).
  void on_agent(const msg::AgentStatus& status, bool alive);
  /// A server's presence (alive) or its loss (alive false; only incarnation need be set).
  void on_server(const msg::ServerPresence& presence, bool alive);
  /// A status sample of any request.
  void on_status(const msg::ExecutionStatus& status);
  /// The status writer of `slot` is gone (no live server holds the request's instance).
  void on_status_lost(uint32_t slot);
  /// A plan revision of any request.
  void on_plan(const msg::Plan& plan);

  /// {"agents": [...], "robots": [{robot_id, agents, queue: [...]}], "servers": [...],
  ///  "active_server": incarnation hex or null}
  nlohmann::json fleet_json() const;
  /// Requests, newest stamp first: id, client, state, revision, progress, robot, queue
  /// position, reason, first_seen, stamp, duration.
  nlohmann::json requests_json() const;
  /// One request's detail: the list fields plus revisions, nodes, active steps, branches,
  /// executed steps (with times), in_flight; nullopt when unknown.
  std::optional<nlohmann::json> request_json(const std::string& id) const;
  /// The plan of one revision as the page draws it: nodes with step ids, kinds, labels and
  /// edges by step id; nullopt when not held.
  std::optional<nlohmann::json> plan_json(const std::string& id, uint32_t revision) const;
  /// The stored plan (motions stripped).
  std::optional<msg::Plan> plan(const std::string& id, uint32_t revision) const;
  /// The stored plan without a copy, with its plan_hash (plan null when not held).
  HeldPlan held_plan(const std::string& id, uint32_t revision) const;

  uint64_t version() const;
  /// Blocks until the version passes `seen` or `timeout` passes; returns what changed since.
  Changes wait_changes(uint64_t seen, std::chrono::milliseconds timeout) const;
  /// Wakes every wait_changes() (shutdown).
  void wake_all();

  size_t request_count() const;
  size_t plan_count() const;

 private:
  struct Revision {
    uint32_t revision = 0;
    msg::PlanStatus status = msg::PlanStatus::kPending;
    std::string reason;
    double planning_time = 0;
    size_t node_count = 0;
    msg::Time stamp;
    uint64_t hash = 0;                      // plan_hash of the latest sample
    std::shared_ptr<const msg::Plan> plan;  // dropped for old requests (max_requests_with_plans)
  };
  struct Request {
    std::optional<msg::ExecutionStatus> status;
    std::string client_id;
    std::map<uint32_t, Revision> revisions;
    std::map<uint32_t, std::string> replan_reasons;  // revision -> reason when it started
    std::chrono::system_clock::time_point first_seen;
    msg::Time stamp;  // latest status or plan stamp
    bool writer_lost = false;
  };
  struct Agent {
    msg::AgentStatus status;
    bool alive = false;
    std::chrono::system_clock::time_point last_heartbeat;
  };
  struct Server {
    msg::ServerPresence presence;
    bool alive = false;
    std::chrono::system_clock::time_point last_seen;
  };

  Request& request_locked(const std::string& id);
  void note_locked(std::string kind, std::string id = "", uint32_t revision = 0, uint64_t hash = 0);
  void trim_requests_locked();
  void trim_plans_locked();
  nlohmann::json request_summary_locked(const std::string& id, const Request& r) const;

  ModelLimits limits_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, Request> requests_;
  std::map<uint32_t, std::string> slots_;  // status slot -> request id it last carried
  std::map<std::pair<std::string, uint8_t>, Agent> agents_;
  std::map<uint64_t, Server> servers_;
  std::deque<Change> log_;
  uint64_t version_ = 0;
  uint64_t wakes_ = 0;
};

/// Seconds since the epoch of a wire time (0 for a zero time).
double seconds(const msg::Time& t);

}  // namespace kvp::client::web
