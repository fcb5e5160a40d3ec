#include "server/engine/agent_registry.h"

namespace kvp::server {

void AgentRegistry::heartbeat(const msg::AgentStatus& status, TimePoint now) {
  auto& info = agents_[{status.robot_id, status.role}];
  info.last = status;
  info.last_seen = now;
  info.alive = status.state != msg::AgentState::kShutdown;
}

void AgentRegistry::lost(const std::string& robot, msg::Role role) {
  if (auto it = agents_.find({robot, role}); it != agents_.end()) it->second.alive = false;
}

std::vector<AgentRegistry::Key> AgentRegistry::expire(TimePoint now) {
  std::vector<Key> out;
  for (auto& [key, info] : agents_) {
    if (info.alive && now - info.last_seen > stale_after_) {
      info.alive = false;
      out.push_back(key);
    }
  }
  return out;
}

bool AgentRegistry::alive(const std::string& robot, msg::Role role) const {
  const auto* info = find(robot, role);
  return info != nullptr && info->alive;
}

const AgentInfo* AgentRegistry::find(const std::string& robot, msg::Role role) const {
  auto it = agents_.find({robot, role});
  return it == agents_.end() ? nullptr : &it->second;
}

std::set<std::string> AgentRegistry::robots() const {
  std::set<std::string> out;
  for (const auto& [key, info] : agents_) out.insert(key.first);
  return out;
}

bool AgentRegistry::able(const std::string& robot, const std::set<msg::Role>& roles) const {
  for (auto role : roles) {
    if (!alive(robot, role)) return false;
  }
  return true;
}

}  // namespace kvp::server
