#pragma once
/// @file
/// Limits of one solve_pddl call: a wall-clock deadline and a bound on the process's resident
/// memory, watched by a thread of its own so that phases which do not poll (grounding,
/// translation) are covered too.
///
/// The watchdog samples every `kPollInterval` (10 ms): when the deadline passes, the resident
/// set size exceeds the memory limit, or the caller's cancel flag is set, it sets `stop()`
/// (which the planner and the validator poll) and records why. If the call has not finished
/// `grace` after that (a phase that cannot be interrupted), it calls the `unresponsive`
/// callback once from its own thread; kvp-plan uses it to print the limit status and exit.
///
/// Thread safety: construct and destroy on the solving thread; stop(), reason() and
/// peak_rss_bytes() may be read from any thread (reason() once stop() is true).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace kvp::pddl {

/// Resident set size of this process in bytes (/proc/self/statm), 0 when unreadable.
[[nodiscard]] std::size_t resident_bytes();

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kPollInterval{10};

  /// @param deadline     when to stop (time limit).
  /// @param memory_limit_bytes 0: no memory limit.
  /// @param cancel       caller's flag (not owned, may be null), forwarded to stop().
  /// @param grace        how long after a stop request `unresponsive` waits.
  /// @param unresponsive called at most once, from the watchdog thread, with the reason and
  ///                     the peak resident set size (bytes)
  ///                     (may be empty: then nothing is called).
  Watchdog(Clock::time_point deadline, std::size_t memory_limit_bytes,
           const std::atomic<bool>* cancel, std::chrono::milliseconds grace,
           std::function<void(const std::string&, std::size_t)> unresponsive);
  ~Watchdog();  ///< Stops and joins the thread.
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  /// Set once a limit is reached or the caller cancelled; never cleared.
  [[nodiscard]] const std::atomic<bool>& stop() const { return stop_; }
  /// Why stop() was set, e.g. "time limit of 60 s reached"; empty while it is not.
  [[nodiscard]] std::string reason() const;
  /// Largest resident set size seen (bytes), sampled every kPollInterval.
  [[nodiscard]] std::size_t peak_rss_bytes() const { return peak_.load(); }
  /// True when the stop came from the memory limit.
  [[nodiscard]] bool memory_limited() const { return memory_hit_.load(); }

 private:
  void run();
  void check(Clock::time_point now);  // samples memory, sets stop_ when a limit is reached
  void request_stop(std::string why);

  Clock::time_point deadline_;
  std::size_t memory_limit_;
  const std::atomic<bool>* cancel_;
  std::chrono::milliseconds grace_;
  std::function<void(const std::string&, std::size_t)> unresponsive_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> memory_hit_{false};
  std::atomic<std::size_t> peak_{0};
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;   // guarded by mutex_
  std::string reason_;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace kvp::pddl
