#include "knowledge/pddl/watchdog.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <optional>
#include <utility>

namespace kvp::pddl {

std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long size = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  if (n != 2) return 0;
  return static_cast<std::size_t>(resident) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

Watchdog::Watchdog(Clock::time_point deadline, std::size_t memory_limit_bytes,
                   const std::atomic<bool>* cancel, std::chrono::milliseconds grace,
                   std::function<void(const std::string&, std::size_t)> unresponsive)
    : deadline_(deadline),
      memory_limit_(memory_limit_bytes),
      cancel_(cancel),
      grace_(grace),
      unresponsive_(std::move(unresponsive)),
      peak_(resident_bytes()) {
  check(Clock::now());  // a flag already set, or a limit already passed, counts at once
  thread_ = std::thread([this] { run(); });
}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::string Watchdog::reason() const {
  std::lock_guard lock(mutex_);
  return reason_;
}

void Watchdog::request_stop(std::string why) {
  {
    std::lock_guard lock(mutex_);
    if (reason_.empty()) reason_ = std::move(why);
  }
  stop_.store(true);
}

void Watchdog::check(Clock::time_point now) {
  const std::size_t rss = resident_bytes();
  if (rss > peak_.load()) peak_.store(rss);
  if (stop_.load()) return;
  if (now >= deadline_) {
    request_stop("time limit reached");
  } else if (memory_limit_ > 0 && rss > memory_limit_) {
    memory_hit_.store(true);
    request_stop(fmt::format("memory limit of {} MB reached (resident {} MB)", memory_limit_ >> 20,
                             rss >> 20));
  } else if (cancel_ != nullptr && cancel_->load()) {
    request_stop("cancelled");
  }
}

void Watchdog::run() {
  std::unique_lock lock(mutex_);
  std::optional<Clock::time_point> stopped_at;
  if (stop_.load()) stopped_at = Clock::now();
  bool called = false;
  while (!done_) {
    lock.unlock();
    const auto now = Clock::now();
    check(now);
    if (stop_.load() && !stopped_at) stopped_at = now;
    if (stopped_at && !called && unresponsive_ && now - *stopped_at >= grace_) {
      called = true;
      unresponsive_(reason(), peak_.load());
    }
    lock.lock();
    if (done_) break;
    wake_.wait_for(lock, kPollInterval);
  }
}

}  // namespace kvp::pddl
