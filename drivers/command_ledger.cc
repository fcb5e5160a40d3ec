#include "drivers/command_ledger.h"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "idl/msg/validate.h"

namespace kvp::drivers {

CommandLedger::Decision CommandLedger::decide(const msg::StepCommand& command,
                                              const std::optional<Id>& running,
                                              const std::vector<std::string>& actions,
                                              uint64_t agent_incarnation) const {
  const Id id{command.incarnation, command.command_id};
  const bool seen = latest_.contains(id);
  const bool is_running = running && *running == id;
  switch (command.kind) {
    case msg::CommandKind::kStop:
      if (is_running) return {Verdict::kStop, {}};
      if (seen) return {Verdict::kResend, {}};
      return {Verdict::kCancelUnknown, "stopped before it was started"};
    case msg::CommandKind::kQuery:
      if (seen) return {Verdict::kResend, {}};
      return {Verdict::kUnknownQuery,
              fmt::format("command {} of server run {:016x} was never received by this agent run",
                          command.command_id, command.incarnation)};
    case msg::CommandKind::kExecute:
      break;
  }
  if (seen) return {Verdict::kResend, {}};
  if (command.agent_incarnation != 0 && command.agent_incarnation != agent_incarnation) {
    return {Verdict::kReject,
            fmt::format("addressed to an earlier run of this agent ({:016x}; this run is {:016x})",
                        command.agent_incarnation, agent_incarnation)};
  }
  if (running) {
    return {Verdict::kReject, fmt::format("busy with command {} of server run {:016x}",
                                          running->command_id, running->incarnation)};
  }
  if (std::find(actions.begin(), actions.end(), command.action) == actions.end()) {
    return {Verdict::kReject, fmt::format("unknown action {} (this agent executes: {})",
                                          msg::excerpt(command.action), fmt::join(actions, ", "))};
  }
  return {Verdict::kExecute, {}};
}

void CommandLedger::record(const msg::StepResult& result) {
  Id key{result.incarnation, result.command_id};
  auto [it, inserted] = latest_.insert_or_assign(key, result);
  if (!inserted) return;
  order_.push_back(key);
  while (order_.size() > capacity_) {
    latest_.erase(order_.front());
    order_.pop_front();
  }
}

const msg::StepResult* CommandLedger::latest(Id id) const {
  auto it = latest_.find(id);
  return it == latest_.end() ? nullptr : &it->second;
}

}  // namespace kvp::drivers
