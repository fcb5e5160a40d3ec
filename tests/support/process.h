#pragma once
// A child process for multi-process tests: started with posix_spawn, its stdout drained by a
// background thread (so a chatty child never blocks on a full pipe) and searchable line by line,
// killed (SIGKILL) and reaped when the object goes out of scope, so a failing test never leaves
// processes behind.

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace kvp::test {

class ChildProcess {
 public:
  /// Starts `argv[0]` with the given arguments; stdout is captured, stderr inherited.
  static std::optional<ChildProcess> spawn(const std::vector<std::string>& argv);

  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ~ChildProcess();

  /// Waits until the child has printed `text`; false on timeout or when it exited without.
  bool wait_for_line(const std::string& text, std::chrono::milliseconds timeout);

  /// Sends a signal (default SIGKILL).
  void kill(int signal = 9);

  /// Waits for exit; the exit status (or -signal), nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);

  pid_t pid() const { return pid_; }
  /// Everything printed so far.
  std::string output() const;

 private:
  struct Output {
    std::mutex mutex;
    std::condition_variable cv;
    std::string text;
    bool eof = false;
  };
  ChildProcess(pid_t pid, int out_fd);
  bool wait_eof(std::chrono::milliseconds timeout);

  pid_t pid_ = -1;
  bool reaped_ = false;
  std::shared_ptr<Output> out_;
  std::thread reader_;
};

}  // namespace kvp::test
