#pragma once
// A fixed pool of planning threads fed from one queue. Jobs never run on Cyclone's threads nor
// on the server's I/O thread, so a long plan never delays another request's execution.

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kvp::server {

/// Thread-safe. The destructor stops the threads after the running jobs return; queued jobs
/// that never started are dropped (callers cancel them first).
class WorkerPool {
 public:
  explicit WorkerPool(size_t threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void post(std::function<void()> job);
  size_t queued() const;

 private:
  void run(std::stop_token stop);

  mutable std::mutex mutex_;
  std::condition_variable_any cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::jthread> threads_;
};

}  // namespace kvp::server
