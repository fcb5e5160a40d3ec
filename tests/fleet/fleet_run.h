#pragma once
// Helpers of the fleet tests: send many requests at once and collect what their statuses said;
// find requests that shared a robot, from the agents' execution logs.

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "robot_fleet.h"

namespace kvp::test {

struct Run {
  std::map<std::string, msg::RequestState> outcome;
  std::map<std::string, std::string> robot;  // the robot of the request's last status
  int queued_statuses = 0;                   // statuses with queue_position > 0
};

// Sends every request at once and waits for all to end (`total` at most).
inline Run run_all(RobotFleet& fleet, const std::vector<msg::PlanRequest>& requests,
                   std::chrono::seconds total, const std::function<void()>& meanwhile = {}) {
  Run run;
  std::mutex m;
  std::vector<client::RequestHandle> handles;
  for (const auto& r : requests) {
    client::Callbacks cb;
    cb.on_status = [&m, &run](const msg::ExecutionStatus& s) {
      std::lock_guard lock(m);
      if (s.queue_position > 0) {
        run.queued_statuses += 1;
        EXPECT_FALSE(s.robot_id.empty()) << "a queued request must name its robot";
      }
      if (!s.robot_id.empty()) run.robot[s.request_id] = s.robot_id;
    };
    client::Timeouts t;
    t.answer = total;
    t.total = total;
    auto h = fleet.client().request(r, std::move(cb), t);
    EXPECT_TRUE(h) << r.request_id << ": " << (h ? "" : h.error().message);
    if (h) handles.push_back(std::move(*h));
  }
  if (meanwhile) meanwhile();
  for (auto& h : handles) {
    auto o = h.result().get();
    std::lock_guard lock(m);
    run.outcome[h.request_id()] = o ? o->state : msg::RequestState::kAborted;
  }
  return run;
}

// Per robot, the request ids of the steps it started, in order; a request whose steps are
// interrupted by another's held the robot at the same time as that one.
inline std::vector<std::string> overlapping_requests(const RobotFleet& fleet) {
  std::map<std::string, std::vector<std::string>> order;
  for (const auto& s : fleet.started_steps()) order[s.robot].push_back(s.request_id);
  std::vector<std::string> out;
  for (const auto& [robot, ids] : order) {
    std::set<std::string> done;
    for (size_t i = 1; i < ids.size(); ++i) {
      if (ids[i] == ids[i - 1]) continue;
      done.insert(ids[i - 1]);
      if (done.contains(ids[i]))
        out.push_back(fmt::format("{}: {} resumed after another", robot, ids[i]));
    }
  }
  return out;
}

}  // namespace kvp::test
