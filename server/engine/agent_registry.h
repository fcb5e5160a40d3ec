#pragma once
// What the server knows of the agents: each (robot, role) with its last heartbeat, state and
// actions, and whether it is alive (liveliness, and heartbeats no older than a bound).

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "idl/msg/types.h"

namespace kvp::server {

struct AgentInfo {
  msg::AgentStatus last;
  std::chrono::steady_clock::time_point last_seen;
  bool alive = false;
};

/// Single-threaded: owned by the engine.
class AgentRegistry {
 public:
  using Key = std::pair<std::string, msg::Role>;
  using TimePoint = std::chrono::steady_clock::time_point;

  explicit AgentRegistry(std::chrono::duration<double> stale_after) : stale_after_(stale_after) {}

  void heartbeat(const msg::AgentStatus& status, TimePoint now);
  /// Marks an agent lost (liveliness lost, disposed, or shut down).
  void lost(const std::string& robot, msg::Role role);
  /// Marks agents whose last heartbeat is older than the bound as lost; returns them.
  std::vector<Key> expire(TimePoint now);

  bool alive(const std::string& robot, msg::Role role) const;
  const AgentInfo* find(const std::string& robot, msg::Role role) const;
  /// Robots that have ever been seen.
  std::set<std::string> robots() const;
  /// Whether every role in `roles` of `robot` is alive.
  bool able(const std::string& robot, const std::set<msg::Role>& roles) const;

 private:
  std::chrono::duration<double> stale_after_;
  std::map<Key, AgentInfo> agents_;
};

}  // namespace kvp::server
