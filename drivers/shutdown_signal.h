#pragma once
// SIGINT/SIGTERM turned into a plain callback on an ordinary thread, so that shutdown can wake
// a DDS waitset (its guard condition) without doing anything in a signal handler.
//
//   int main() {
//     kvp::drivers::ShutdownSignal signals;  // first, before any thread (DDS) is started
//     ...
//     signals.on_signal([&] { agent->request_shutdown(); });
//     agent->run();
//   }

#include <csignal>
#include <functional>
#include <mutex>
#include <thread>

namespace kvp::drivers {

/// Blocks SIGINT and SIGTERM in the calling thread (and so in every thread started after it)
/// and waits for them on a thread of its own. Create one, in main, before starting threads.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// Sets what to call (on the signal thread) at the first SIGINT/SIGTERM; called at once if
  /// one has arrived already.
  void on_signal(std::function<void()> callback);

  /// The signal received, 0 if none yet.
  int received() const;

 private:
  sigset_t set_;
  mutable std::mutex mutex_;
  std::function<void()> callback_;
  int received_ = 0;
  bool closing_ = false;
  std::thread thread_;
};

}  // namespace kvp::drivers
