#pragma once
// The agent's memory of the commands it has seen, and the protocol decision for each incoming
// command (idl/README.md "A step"). Pure logic, no DDS: unit-tested on its own.
//
//   CommandLedger ledger;
//   auto d = ledger.decide(command, running_id, backend.actions());
//   switch (d.verdict) { case Verdict::kExecute: ...; case Verdict::kResend: ...; }
//   ledger.record(result);  // every result the agent publishes

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "idl/msg/types.h"

namespace kvp::drivers {

/// Thread safety: none; the agent runtime uses it from its loop thread only.
class CommandLedger {
 public:
  enum class Verdict {
    kExecute,        // a new command the agent can run now: ACCEPT it and start
    kResend,         // a command seen before: write its latest result again, run nothing
    kReject,         // a new command that cannot run (busy, unknown action): REJECTED, reason
    kStop,           // COMMAND_STOP for the running command: stop it (CANCELED when it halts)
    kCancelUnknown,  // COMMAND_STOP for an id never seen: remember it as CANCELED, so that a
                     // late EXECUTE with that id never runs
  };
  struct Decision {
    Verdict verdict;
    std::string reason;  // for kReject
  };

  /// Remembers the latest results of at most `capacity` commands (the oldest are forgotten; a
  /// server never re-sends a command that old). A command is identified by its request_id and
  /// command_id together: command ids are unique per server run only, so a restarted server
  /// that counts from 1 again is not mistaken for a repetition (its requests have new ids).
  explicit CommandLedger(size_t capacity = 4096) : capacity_(capacity) {}

  /// What to do with `command` (already known to be addressed to this agent), given the id of
  /// the command running now (0: idle) and the actions the backend executes.
  Decision decide(const msg::StepCommand& command, uint64_t running,
                  const std::vector<std::string>& actions) const;

  /// Records `result` as the latest for its (request_id, command_id).
  void record(const msg::StepResult& result);

  /// The latest result recorded for the command, or nullptr.
  const msg::StepResult* latest(const std::string& request_id, uint64_t command_id) const;

  size_t size() const { return latest_.size(); }

 private:
  size_t capacity_;
  using Key = std::pair<std::string, uint64_t>;  // request_id, command_id
  std::map<Key, msg::StepResult> latest_;
  std::deque<Key> order_;  // insertion order, for forgetting the oldest
};

}  // namespace kvp::drivers
