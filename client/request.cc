#include "client/request.h"

#include <algorithm>

#include <fmt/format.h>

#include "idl/msg/names.h"

namespace kvp::client {
namespace detail {
namespace {

constexpr size_t kHistoryLimit = 1024;
constexpr auto kPlanGrace = std::chrono::milliseconds(500);

std::string ms(std::chrono::milliseconds d) { return fmt::format("{:.1f} s", d.count() / 1000.0); }

}  // namespace

RequestState::RequestState(std::string request_id, Callbacks callbacks, Timeouts timeouts)
    : request_id_(std::move(request_id)),
      callbacks_(std::move(callbacks)),
      timeouts_(timeouts),
      started_(Clock::now()) {
  plan_future_ = plan_promise_.get_future().share();
  result_future_ = result_promise_.get_future().share();
}

bool RequestState::done() const {
  std::lock_guard lock(mutex_);
  return done_;
}

void RequestState::settle_plan_locked(Result<msg::Plan> plan) {
  if (plan_set_) return;
  plan_set_ = true;
  plan_promise_.set_value(std::move(plan));
}

RequestState::Deferred RequestState::finish_locked(Result<Outcome> result) {
  Deferred out;
  if (done_) return out;
  done_ = true;
  pending_terminal_.reset();
  if (!plan_set_) {
    if (result) {
      settle_plan_locked(std::unexpected(Error{
          ErrorCode::kNoPlan, fmt::format("request {} ended {} without a plan: {}", request_id_,
                                          to_string(result->state), result->reason)}));
    } else {
      settle_plan_locked(std::unexpected(result.error()));
    }
  }
  if (callbacks_.on_done) out.push_back([cb = callbacks_.on_done, result] { cb(result); });
  // Last: the result is delivered once the callbacks queued before it (and on_done) have run.
  out.push_back([self = shared_from_this(), result] {
    std::lock_guard lock(self->mutex_);
    self->result_promise_.set_value(result);
    self->changed_.notify_all();
  });
  return out;
}

RequestState::Deferred RequestState::on_plan(const msg::Plan& plan) {
  std::lock_guard lock(mutex_);
  Deferred out;
  if (done_) return out;  // nothing after the end: no callback once the result is delivered
  if (plan_ && plan.revision < plan_->revision) return out;
  answered_ = true;
  plan_ = plan;
  ++updates_;
  settle_plan_locked(plan);
  if (callbacks_.on_plan) out.push_back([cb = callbacks_.on_plan, plan] { cb(plan); });
  if (pending_terminal_ && plan.revision >= pending_terminal_->revision) {
    auto status = *pending_terminal_;
    auto more = finish_locked(Outcome{status.state, status.reason, status, plan_});
    out.insert(out.end(), more.begin(), more.end());
  }
  changed_.notify_all();
  return out;
}

RequestState::Deferred RequestState::on_status(const msg::ExecutionStatus& status) {
  std::lock_guard lock(mutex_);
  Deferred out;
  if (done_) return out;
  answered_ = true;
  writers_lost_at_.reset();  // a server publishes about it (again, after a takeover)
  status_ = status;
  history_.push_back(status);
  if (history_.size() > kHistoryLimit) history_.pop_front();
  ++updates_;
  ++statuses_;
  if (callbacks_.on_status) out.push_back([cb = callbacks_.on_status, status] { cb(status); });
  if (msg::is_terminal(status.state)) {
    const bool plan_expected = status.revision > 0 && (!plan_ || plan_->revision < status.revision);
    if (plan_expected) {
      pending_terminal_ = status;
      pending_until_ = Clock::now() + kPlanGrace;
    } else {
      auto more = finish_locked(Outcome{status.state, status.reason, status, plan_});
      out.insert(out.end(), more.begin(), more.end());
    }
  }
  changed_.notify_all();
  return out;
}

RequestState::Deferred RequestState::on_writers_lost() {
  std::lock_guard lock(mutex_);
  if (done_ || pending_terminal_) return {};
  if (timeouts_.takeover.count() > 0) {
    // A standby server may take it over: on_tick decides after the takeover time-out.
    if (!writers_lost_at_) writers_lost_at_ = Clock::now();
    return {};
  }
  return finish_locked(std::unexpected(Error{
      ErrorCode::kServerLost,
      fmt::format("the server stopped publishing about request {} before it ended (last state: {})",
                  request_id_, status_ ? to_string(status_->state) : "none")}));
}

RequestState::Deferred RequestState::on_tick(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (done_) return {};
  if (pending_terminal_ && now >= pending_until_) {
    auto status = *pending_terminal_;
    return finish_locked(Outcome{status.state, status.reason, status, plan_});
  }
  if (pending_terminal_) return {};
  if (writers_lost_at_ && now - *writers_lost_at_ >= timeouts_.takeover) {
    return finish_locked(std::unexpected(Error{
        ErrorCode::kServerLost,
        fmt::format("the server stopped publishing about request {} before it ended (last state: "
                    "{}), and no standby server took it over within {}",
                    request_id_, status_ ? to_string(status_->state) : "none",
                    ms(timeouts_.takeover))}));
  }
  const auto elapsed = now - started_;
  if (!answered_ && timeouts_.answer.count() > 0 && elapsed >= timeouts_.answer) {
    return finish_locked(std::unexpected(Error{
        ErrorCode::kTimeout,
        fmt::format("no answer about request {} within {}: is a server running on this domain?",
                    request_id_, ms(timeouts_.answer))}));
  }
  if (!plan_ && timeouts_.plan.count() > 0 && elapsed >= timeouts_.plan) {
    return finish_locked(
        std::unexpected(Error{ErrorCode::kTimeout, fmt::format("no plan for request {} within {}",
                                                               request_id_, ms(timeouts_.plan))}));
  }
  if (timeouts_.total.count() > 0 && elapsed >= timeouts_.total) {
    return finish_locked(std::unexpected(
        Error{ErrorCode::kTimeout,
              fmt::format("request {} did not end within {} (last state: {})", request_id_,
                          ms(timeouts_.total), status_ ? to_string(status_->state) : "none")}));
  }
  return {};
}

RequestState::Deferred RequestState::fail(Error error) {
  std::lock_guard lock(mutex_);
  return finish_locked(std::unexpected(std::move(error)));
}

std::optional<RequestState::Clock::time_point> RequestState::next_deadline() const {
  std::lock_guard lock(mutex_);
  if (done_) return std::nullopt;
  if (pending_terminal_) return pending_until_;
  std::optional<Clock::time_point> next;
  auto consider = [&](std::chrono::milliseconds d, bool active) {
    if (!active || d.count() <= 0) return;
    const auto t = started_ + d;
    if (!next || t < *next) next = t;
  };
  consider(timeouts_.answer, !answered_);
  consider(timeouts_.plan, !plan_);
  consider(timeouts_.total, true);
  return next;
}

}  // namespace detail

std::optional<msg::Plan> RequestHandle::latest_plan() const {
  std::lock_guard lock(state_->mutex_);
  return state_->plan_;
}

std::optional<msg::ExecutionStatus> RequestHandle::latest_status() const {
  std::lock_guard lock(state_->mutex_);
  return state_->status_;
}

std::vector<msg::ExecutionStatus> RequestHandle::status_history() const {
  std::lock_guard lock(state_->mutex_);
  return {state_->history_.begin(), state_->history_.end()};
}

std::vector<msg::ExecutionStatus> RequestHandle::statuses_since(uint64_t first,
                                                                uint64_t& next) const {
  std::lock_guard lock(state_->mutex_);
  const uint64_t oldest = state_->statuses_ - state_->history_.size();
  std::vector<msg::ExecutionStatus> out;
  for (uint64_t i = std::max(first, oldest); i < state_->statuses_; ++i) {
    out.push_back(state_->history_[static_cast<size_t>(i - oldest)]);
  }
  next = state_->statuses_;
  return out;
}

uint64_t RequestHandle::updates() const {
  std::lock_guard lock(state_->mutex_);
  return state_->updates_;
}

std::optional<msg::ExecutionStatus> RequestHandle::wait_for_status(
    const std::function<bool(const msg::ExecutionStatus&)>& pred,
    std::chrono::milliseconds timeout) const {
  std::unique_lock lock(state_->mutex_);
  uint64_t next = 0;  // number of the next status to check (statuses are numbered from 0)
  std::optional<msg::ExecutionStatus> found;
  auto scan = [&] {
    const uint64_t oldest = state_->statuses_ - state_->history_.size();
    for (next = std::max(next, oldest); next < state_->statuses_; ++next) {
      const auto& s = state_->history_[static_cast<size_t>(next - oldest)];
      if (pred(s)) {
        found = s;
        return true;
      }
    }
    return false;
  };
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!scan()) {
    if (state_->result_future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      break;
    if (state_->changed_.wait_until(lock, end) == std::cv_status::timeout) {
      scan();
      break;
    }
  }
  return found;
}

uint64_t RequestHandle::wait_for_update(uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(state_->mutex_);
  state_->changed_.wait_for(lock, timeout, [&] {
    return state_->updates_ > seen ||
           state_->result_future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  });
  return state_->updates_;
}

}  // namespace kvp::client
