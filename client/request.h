#pragma once
// One request as a client sees it: its plan revisions, its execution status updates and its
// terminal outcome, reachable through futures, callbacks or blocking waits.
//
//   auto handle = client.request(req).value();
//   auto plan = handle.plan().get();            // Result<msg::Plan>: the first revision
//   auto outcome = handle.result().get();       // Result<Outcome>: terminal state and reason
//   if (outcome && outcome->state == msg::RequestState::kSucceeded) ...
//
// Every future becomes ready: with a value, or with an Error (time-out, server lost, client
// shut down). Nothing waits forever unless the caller disables every time-out.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "client/error.h"
#include "idl/msg/types.h"

namespace kvp::client {

/// How a request ended.
struct Outcome {
  msg::RequestState state = msg::RequestState::kAborted;  // always a terminal state
  std::string reason;
  msg::ExecutionStatus status;    // the terminal status sample
  std::optional<msg::Plan> plan;  // the latest plan revision received, if any
  bool succeeded() const { return state == msg::RequestState::kSucceeded; }
};

/// Time-outs of one request, measured from request() or follow(). Zero disables one.
struct Timeouts {
  /// Until the first sample about the request (status or plan): a server that never answers.
  std::chrono::milliseconds answer{std::chrono::seconds(10)};
  /// Until the first plan sample; 0: no limit beyond `answer` and `total`.
  std::chrono::milliseconds plan{0};
  /// Until the terminal state; 0: no limit (a lost server is still detected).
  std::chrono::milliseconds total{0};
  /// After the server's writers are lost, how long to wait for a standby server to take the
  /// request over (it publishes the request's status again) before the request fails as
  /// "server lost". Above the servers' presence lease plus a second (server/README.md).
  std::chrono::milliseconds takeover{std::chrono::seconds(10)};
};

/// Called on the Client's background thread, in the order events arrive, never with a lock of
/// the library held. They must return quickly and must not destroy the Client; calling
/// Client::cancel() or reading a RequestHandle from them is allowed.
struct Callbacks {
  std::function<void(const msg::Plan&)> on_plan;               // every revision
  std::function<void(const msg::ExecutionStatus&)> on_status;  // every status update
  std::function<void(const Result<Outcome>&)> on_done;         // exactly once
};

namespace detail {

/// State shared by the Client's background thread and the handles. Internal.
// The result future becomes ready only after every callback of the request has run, the last
// being on_done: no callback runs after a caller's result().get() has returned, so callbacks may
// capture locals of the thread waiting for the result.
class RequestState : public std::enable_shared_from_this<RequestState> {
 public:
  using Clock = std::chrono::steady_clock;
  using Deferred = std::vector<std::function<void()>>;

  RequestState(std::string request_id, Callbacks callbacks, Timeouts timeouts);

  // Events from the background thread; each returns the callbacks to run (outside locks).
  Deferred on_plan(const msg::Plan& plan);
  Deferred on_status(const msg::ExecutionStatus& status);
  Deferred on_writers_lost();
  Deferred on_tick(Clock::time_point now);
  Deferred fail(Error error);

  /// The next moment on_tick() has work to do, if any.
  std::optional<Clock::time_point> next_deadline() const;
  bool done() const;

  const std::string request_id_;
  std::shared_future<Result<msg::Plan>> plan_future_;
  std::shared_future<Result<Outcome>> result_future_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<msg::Plan> plan_;               // latest revision
  std::optional<msg::ExecutionStatus> status_;  // latest
  std::deque<msg::ExecutionStatus> history_;    // bounded, oldest first
  uint64_t updates_ = 0;                        // plans + statuses received
  uint64_t statuses_ = 0;                       // statuses received; history_ holds the last ones

 private:
  Deferred finish_locked(Result<Outcome> result);
  void settle_plan_locked(Result<msg::Plan> plan);

  const Callbacks callbacks_;
  const Timeouts timeouts_;
  const Clock::time_point started_;
  bool answered_ = false;
  bool plan_set_ = false;
  bool done_ = false;
  // A terminal status that names a plan revision not received yet waits for it this long:
  // plan and status travel on different topics, so their order of arrival is not guaranteed.
  std::optional<msg::ExecutionStatus> pending_terminal_;
  // When the server's writers of this request were lost; a status from a server that took over
  // clears it, the takeover time-out after it ends the request.
  std::optional<Clock::time_point> writers_lost_at_;
  Clock::time_point pending_until_{};
  std::promise<Result<msg::Plan>> plan_promise_;
  std::promise<Result<Outcome>> result_promise_;
};

}  // namespace detail

/// A request being followed. Cheap to copy (shares its state); valid after the Client is gone
/// (its futures are then ready with kShutdown if the request had not ended). Thread-safe.
class RequestHandle {
 public:
  explicit RequestHandle(std::shared_ptr<detail::RequestState> state) : state_(std::move(state)) {}

  const std::string& request_id() const { return state_->request_id_; }

  /// The first plan revision (any PlanStatus, e.g. PLAN_INVALID with its reason).
  std::shared_future<Result<msg::Plan>> plan() const { return state_->plan_future_; }
  /// The terminal outcome.
  std::shared_future<Result<Outcome>> result() const { return state_->result_future_; }

  /// Snapshots of what has arrived so far.
  std::optional<msg::Plan> latest_plan() const;
  std::optional<msg::ExecutionStatus> latest_status() const;
  /// The status updates received, oldest first (the latest 1024).
  std::vector<msg::ExecutionStatus> status_history() const;
  bool done() const { return state_->done(); }

  /// Blocks until a received status satisfies `pred` (already received ones count) or the
  /// time-out passes or the request ended without one; the matching status or nullopt.
  /// `pred` runs with the handle's lock held: it must not call the handle.
  std::optional<msg::ExecutionStatus> wait_for_status(
      const std::function<bool(const msg::ExecutionStatus&)>& pred,
      std::chrono::milliseconds timeout) const;

  /// The statuses numbered `first` and later (the first status received is number 0), as far as
  /// the history still holds them; `next` is set to the number of the next status to come.
  std::vector<msg::ExecutionStatus> statuses_since(uint64_t first, uint64_t& next) const;
  /// Number of plan and status samples received so far.
  uint64_t updates() const;
  /// Blocks until more than `seen` plan or status samples were received, the request ended, or
  /// the time-out passed; returns updates().
  uint64_t wait_for_update(uint64_t seen, std::chrono::milliseconds timeout) const;

 private:
  std::shared_ptr<detail::RequestState> state_;
};

}  // namespace kvp::client
