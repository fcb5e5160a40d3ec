#pragma once
// A child process for multi-process tests: started with posix_spawn, its stdout readable line by
// line, killed (SIGKILL) and reaped when the object goes out of scope, so a failing test never
// leaves processes behind.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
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

  /// Waits until the child prints a line containing `text`; false on timeout or exit.
  bool wait_for_line(const std::string& text, std::chrono::milliseconds timeout);

  /// Sends a signal (default SIGKILL).
  void kill(int signal = 9);

  /// Waits for exit; the exit status (or -signal), nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);

  pid_t pid() const { return pid_; }
  const std::string& output() const { return output_; }

 private:
  ChildProcess(pid_t pid, int out_fd) : pid_(pid), out_fd_(out_fd) {}
  pid_t pid_ = -1;
  int out_fd_ = -1;
  bool reaped_ = false;
  std::string output_;
};

}  // namespace kvp::test
