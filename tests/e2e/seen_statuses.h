#pragma once
// What an end-to-end test prints when a request does not end as it should: every status the
// client saw (which server run wrote it, state, revision, active steps, reason), and the epoch a
// server run claimed, read from its log.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <regex>
#include <string>

#include <fmt/format.h>

#include "idl/msg/names.h"
#include "idl/msg/types.h"

namespace kvp::test {

/// Thread-safe: the client calls add() on its own thread, the test reads text().
class SeenStatuses {
 public:
  void add(const msg::ExecutionStatus& s) {
    const double t =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::string steps;
    for (auto id : s.active_steps) steps += fmt::format("{}{}", steps.empty() ? "" : ",", id);
    std::lock_guard lock(mutex_);
    text_ += fmt::format("  {:.3f} run {:016x} {} r{} active [{}] {}\n", t, s.server_incarnation,
                         msg::to_string(s.state), s.revision, steps, s.reason);
  }
  std::string text() const {
    std::lock_guard lock(mutex_);
    return text_.empty() ? "  (none)\n" : text_;
  }

 private:
  mutable std::mutex mutex_;
  std::string text_;
};

/// The epoch of the last "active (epoch N)" line of a server's log; nullopt without one.
inline std::optional<int64_t> claimed_epoch(const std::string& log) {
  static const std::regex re(R"(active \(epoch (\d+)\))");
  std::optional<int64_t> epoch;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it) {
    epoch = std::stoll((*it)[1].str());
  }
  return epoch;
}

}  // namespace kvp::test
