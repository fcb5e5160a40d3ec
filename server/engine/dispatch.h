#pragma once
// Fleet dispatch: which robot executes a request, and each robot's queue. Pure (no DDS, no
// clock), so the policy is unit-tested on its own (tests/fleet/dispatch_test.cc).
//
// The cost of giving a request to a robot, compared lexicographically (lowest wins):
//   1. idle before busy: a robot nobody holds and nobody waits for is idle;
//   2. the shortest queue: the requests that would be served on it before this one (the one
//      holding it, plus those waiting ahead);
//   3. the distance (m) from the robot's base to the task's objects, where the world state gives
//      both poses; a robot without a known distance comes after those with one;
//   4. the robot id, so that the choice is deterministic.
// Only able robots (alive agents for every role the plan needs) are candidates. A request
// already waiting for a robot stays there unless another robot is strictly cheaper (no
// moving between equals).
//
//   std::vector<dispatch::Candidate> c = {{.robot_id = "r1", .busy = true, .ahead = 2},
//                                         {.robot_id = "r2", .busy = false, .ahead = 0}};
//   auto best = dispatch::choose(c, std::nullopt);  // 1: r2 is idle
//
// RobotQueues keeps, per robot, the requests waiting for it in arrival order; the engine keeps
// which request holds each robot. Together: a robot is held by at most one request, and only the
// first request waiting for it may take it when it is free.
//
// Thread safety: none; the engine's thread owns the queues.

#include <algorithm>
#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

namespace kvp::server::dispatch {

/// One robot as seen by one request.
struct Candidate {
  std::string robot_id;
  bool able = true;                ///< alive agents for every role the plan needs
  bool busy = false;               ///< another request holds it
  size_t ahead = 0;                ///< requests waiting for it that would be served before this one
  std::optional<double> distance;  ///< m, base to the task's objects, when known
};

/// The cost of a candidate, lowest first (see the top of this file).
struct Cost {
  bool not_idle = false;
  size_t queue = 0;  ///< busy (0/1) + ahead
  bool no_distance = false;
  double distance = 0;  ///< m
  std::string robot_id;
  auto operator<=>(const Cost&) const = default;
};

Cost cost_of(const Candidate& c);

/// The index of the cheapest able candidate, or nullopt when none is able. `current`: the index
/// of the robot the request already waits for; kept when no candidate is strictly cheaper.
std::optional<size_t> choose(std::span<const Candidate> candidates, std::optional<size_t> current);

/// Whether a request may take the candidate's robot now: nobody holds it and nobody waits
/// ahead.
inline bool free_now(const Candidate& c) { return !c.busy && c.ahead == 0; }

/// The 2D distance (m) from a base position to the nearest of the task's object positions;
/// nullopt without objects.
std::optional<double> nearest_distance(double base_x, double base_y,
                                       std::span<const std::pair<double, double>> objects);

/// Per robot, the requests waiting for it, first come first served. Key: any ordered type
/// (the engine's RequestKey).
template <class Key>
class RobotQueues {
 public:
  /// Puts `key` at the end of `robot`'s queue, leaving any queue it was in. Returns its
  /// 1-based position there.
  size_t enqueue(const std::string& robot, const Key& key) {
    if (auto at = robot_of_.find(key); at != robot_of_.end()) {
      if (at->second == robot) return *position(key);
      remove(key);
    }
    queues_[robot].push_back(key);
    robot_of_[key] = robot;
    return queues_[robot].size();
  }

  /// Removes `key` from whatever queue holds it (no-op if none).
  void remove(const Key& key) {
    auto at = robot_of_.find(key);
    if (at == robot_of_.end()) return;
    auto& q = queues_[at->second];
    q.erase(std::remove(q.begin(), q.end(), key), q.end());
    if (q.empty()) queues_.erase(at->second);
    robot_of_.erase(at);
  }

  /// Drops every waiting key for which `keep(key)` is false (requests that ended elsewhere).
  template <class Pred>
  void retain(Pred keep) {
    std::vector<Key> gone;
    for (const auto& [key, robot] : robot_of_) {
      if (!keep(key)) gone.push_back(key);
    }
    for (const auto& key : gone) remove(key);
  }

  /// The robot `key` waits for, if any.
  std::optional<std::string> robot_of(const Key& key) const {
    auto at = robot_of_.find(key);
    if (at == robot_of_.end()) return std::nullopt;
    return at->second;
  }

  /// 1-based position of `key` in its robot's queue.
  std::optional<size_t> position(const Key& key) const {
    auto at = robot_of_.find(key);
    if (at == robot_of_.end()) return std::nullopt;
    const auto& q = queues_.at(at->second);
    return static_cast<size_t>(std::find(q.begin(), q.end(), key) - q.begin()) + 1;
  }

  /// How many requests wait for `robot`.
  size_t waiting(const std::string& robot) const {
    auto at = queues_.find(robot);
    return at == queues_.end() ? 0 : at->second.size();
  }

  /// The requests `key` would have ahead of it on `robot`: those before it if it waits there,
  /// else all that wait there.
  size_t ahead_of(const std::string& robot, const Key& key) const {
    auto at = robot_of_.find(key);
    if (at != robot_of_.end() && at->second == robot) return *position(key) - 1;
    return waiting(robot);
  }

  size_t total() const { return robot_of_.size(); }

 private:
  std::map<std::string, std::deque<Key>> queues_;
  std::map<Key, std::string> robot_of_;
};

}  // namespace kvp::server::dispatch
