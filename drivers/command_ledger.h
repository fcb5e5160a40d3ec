#pragma once
// The agent's memory of the commands it has seen, and the protocol decision for each incoming
// command (idl/README.md "A step"). Pure logic, no DDS: unit-tested on its own.
//
//   CommandLedger ledger;
//   auto d = ledger.decide(command, running, backend.actions(), agent_incarnation);
//   switch (d.verdict) { case Verdict::kExecute: ...; case Verdict::kResend: ...; }
//   ledger.record(result);  // every result the agent publishes

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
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
    kUnknownQuery,   // COMMAND_QUERY for a command never seen: answer REJECTED ("never
                     // received") and remember that, so that a late EXECUTE never runs
  };
  /// A command's name: the issuing server run and its id within that run.
  struct Id {
    uint64_t incarnation = 0;
    uint64_t command_id = 0;
    auto operator<=>(const Id&) const = default;
  };
  struct Decision {
    Verdict verdict;
    std::string reason;  // for kReject
  };

  /// Remembers the latest results of at most `capacity` commands (the oldest are forgotten; a
  /// server never re-sends a command that old). A command is identified by the issuing server's
  /// incarnation and its command_id: ids are unique per server run only, so a restarted server
  /// that counts from 1 again is never answered from an entry of its predecessor, whatever
  /// request ids its clients chose.
  explicit CommandLedger(size_t capacity = 4096) : capacity_(capacity) {}

  /// What to do with `command` (already known to be addressed to this agent), given the
  /// command running now (nullopt: idle), the actions the backend executes and this agent
  /// run's incarnation (a command addressed to another run of the agent is rejected).
  Decision decide(const msg::StepCommand& command, const std::optional<Id>& running,
                  const std::vector<std::string>& actions, uint64_t agent_incarnation) const;

  /// Records `result` as the latest for its (incarnation, command_id).
  void record(const msg::StepResult& result);

  /// The latest result recorded for the command, or nullptr.
  const msg::StepResult* latest(Id id) const;

  size_t size() const { return latest_.size(); }

 private:
  size_t capacity_;
  std::map<Id, msg::StepResult> latest_;
  std::deque<Id> order_;  // insertion order, for forgetting the oldest
};

}  // namespace kvp::drivers
