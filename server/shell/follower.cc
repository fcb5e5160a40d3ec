#include "server/shell/follower.h"

#include <set>
#include <tuple>

namespace kvp::server {
namespace {
auto order(const msg::ExecutionStatus& s) {
  return std::make_tuple(s.revision, s.executed.size(), s.stamp.sec, s.stamp.nanosec);
}
}  // namespace

void Follower::on_status(const msg::ExecutionStatus& s) {
  const RequestKey key{s.client_id, s.request_id};
  auto it = statuses_.find(key);
  if (it == statuses_.end()) {
    statuses_.emplace(key, s);
    if (msg::is_terminal(s.state)) finished(key);
    return;
  }
  // A terminal status is final; otherwise the later one wins (samples of one writer arrive
  // in order, but a re-published one after a takeover may repeat an earlier state).
  if (msg::is_terminal(it->second.state) && !msg::is_terminal(s.state)) return;
  if (msg::is_terminal(s.state) && !msg::is_terminal(it->second.state)) finished(key);
  if (msg::is_terminal(s.state) || order(s) >= order(it->second)) it->second = s;
}

void Follower::finished(const RequestKey& key) {
  finished_.push_back(key);
  while (finished_.size() > finished_kept_) {
    const auto old = finished_.front();
    finished_.pop_front();
    requests_.erase(old);
    statuses_.erase(old);
    plans_.erase(old);
    cancels_.erase(old);
  }
}

void Follower::on_plan(const msg::Plan& p) {
  const RequestKey key{p.client_id, p.request_id};
  auto it = plans_.find(key);
  if (it == plans_.end() || p.revision >= it->second.revision) plans_[key] = p;
}

std::vector<Follower::Entry> Follower::entries() const {
  std::set<RequestKey> keys;
  for (const auto& [k, v] : requests_) keys.insert(k);
  for (const auto& [k, v] : statuses_) keys.insert(k);
  std::vector<Entry> out;
  for (const auto& k : keys) {
    Entry e{k, {}, {}, {}, {}};
    if (auto it = requests_.find(k); it != requests_.end()) e.request = it->second;
    if (auto it = statuses_.find(k); it != statuses_.end()) e.status = it->second;
    if (auto it = plans_.find(k); it != plans_.end()) e.plan = it->second;
    if (auto it = cancels_.find(k); it != cancels_.end()) e.cancel = it->second;
    out.push_back(std::move(e));
  }
  return out;
}

size_t Follower::live() const {
  size_t n = 0;
  for (const auto& [k, s] : statuses_) n += msg::is_terminal(s.state) ? 0 : 1;
  return n;
}

}  // namespace kvp::server
