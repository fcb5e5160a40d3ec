#include "drivers/shutdown_signal.h"

#include <pthread.h>

namespace kvp::drivers {

ShutdownSignal::ShutdownSignal() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  thread_ = std::thread([this] {
    while (true) {
      int sig = 0;
      if (sigwait(&set_, &sig) != 0) continue;
      std::function<void()> callback;
      {
        std::lock_guard lock(mutex_);
        if (closing_) return;
        if (received_ != 0) continue;
        received_ = sig;
        callback = callback_;
      }
      if (callback) callback();
    }
  });
}

ShutdownSignal::~ShutdownSignal() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  // The signal is blocked everywhere, so this stays pending until the thread's sigwait takes it.
  pthread_kill(thread_.native_handle(), SIGTERM);
  thread_.join();
}

void ShutdownSignal::on_signal(std::function<void()> callback) {
  bool now = false;
  {
    std::lock_guard lock(mutex_);
    callback_ = callback;
    now = received_ != 0;
  }
  if (now && callback) callback();
}

int ShutdownSignal::received() const {
  std::lock_guard lock(mutex_);
  return received_;
}

}  // namespace kvp::drivers
