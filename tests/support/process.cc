#include "process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <utility>

extern char** environ;

namespace kvp::test {

std::optional<ChildProcess> ChildProcess::spawn(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return std::nullopt;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    return std::nullopt;
  }
  return ChildProcess(pid, fds[0]);
}

ChildProcess::ChildProcess(pid_t pid, int out_fd) : pid_(pid), out_(std::make_shared<Output>()) {
  // The reader owns the fd and the shared buffer outlives both sides.
  reader_ = std::thread([out = out_, out_fd] {
    char buf[4096];
    while (true) {
      const ssize_t n = read(out_fd, buf, sizeof buf);
      if (n <= 0) break;
      std::lock_guard lock(out->mutex);
      out->text.append(buf, static_cast<size_t>(n));
      out->cv.notify_all();
    }
    close(out_fd);
    std::lock_guard lock(out->mutex);
    out->eof = true;
    out->cv.notify_all();
  });
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)),
      reaped_(other.reaped_),
      out_(std::move(other.out_)),
      reader_(std::move(other.reader_)) {}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) {
    ::kill(pid_, SIGKILL);
    (void)wait(std::chrono::seconds(5));
  }
  // The pipe reaches EOF once the child (and any process that inherited it) is gone; a
  // grandchild still holding it must not hang the test, so give up waiting after 2 s.
  if (reader_.joinable()) {
    if (wait_eof(std::chrono::seconds(2))) {
      reader_.join();
    } else {
      reader_.detach();  // it owns a reference to the buffer
    }
  }
}

bool ChildProcess::wait_eof(std::chrono::milliseconds timeout) {
  if (!out_) return true;
  std::unique_lock lock(out_->mutex);
  return out_->cv.wait_for(lock, timeout, [&] { return out_->eof; });
}

bool ChildProcess::wait_for_line(const std::string& text, std::chrono::milliseconds timeout) {
  std::unique_lock lock(out_->mutex);
  return out_->cv.wait_for(lock, timeout, [&] {
    return out_->text.find(text) != std::string::npos || out_->eof;
  }) && out_->text.find(text) != std::string::npos;
}

std::string ChildProcess::output() const {
  std::lock_guard lock(out_->mutex);
  return out_->text;
}

void ChildProcess::kill(int signal) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, signal);
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (reaped_ || pid_ <= 0) return std::nullopt;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      (void)wait_eof(std::chrono::seconds(1));  // so output() holds all it printed
      return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    }
    if (r < 0) return std::nullopt;
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace kvp::test
