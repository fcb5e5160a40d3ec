#pragma once
// What a standby server keeps from the wire so that, on taking over, it has what the active
// server had (server/README.md, "Standby servers"): every request clients offer, the active
// server's latest status per request (the executed history, sensing outcomes, world effects, the
// command in flight, the slot) and its latest plan per request, and cancels not yet applied.
//
// Not thread-safe: the server's I/O thread owns it.

#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "idl/msg/types.h"
#include "server/engine/engine.h"

namespace kvp::server {

class Follower {
 public:
  /// `finished_kept`: finished requests remembered (the oldest are forgotten beyond it).
  explicit Follower(size_t finished_kept = 1000) : finished_kept_(finished_kept) {}
  void on_request(const msg::PlanRequest& r) { requests_[{r.client_id, r.request_id}] = r; }
  void on_cancel(const msg::Cancel& c) { cancels_[{c.client_id, c.request_id}] = c; }
  /// The active server's status; a later revision or stamp replaces an earlier one.
  void on_status(const msg::ExecutionStatus& s);
  void on_plan(const msg::Plan& p);

  struct Entry {
    RequestKey key;
    std::optional<msg::PlanRequest> request;  // missing: its client's sample never arrived
    std::optional<msg::ExecutionStatus> status;
    std::optional<msg::Plan> plan;
    std::optional<msg::Cancel> cancel;
  };
  /// Everything known, one entry per request.
  std::vector<Entry> entries() const;
  size_t live() const;
  void clear() { *this = Follower(finished_kept_); }

 private:
  void finished(const RequestKey& key);
  std::map<RequestKey, msg::PlanRequest> requests_;
  std::map<RequestKey, msg::ExecutionStatus> statuses_;
  std::map<RequestKey, msg::Plan> plans_;
  std::map<RequestKey, msg::Cancel> cancels_;
  size_t finished_kept_;
  std::deque<RequestKey> finished_;  // oldest first
};

}  // namespace kvp::server
