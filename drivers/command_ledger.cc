#include "drivers/command_ledger.h"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace kvp::drivers {

CommandLedger::Decision CommandLedger::decide(const msg::StepCommand& command, uint64_t running,
                                              const std::vector<std::string>& actions) const {
  const bool seen = latest_.contains({command.request_id, command.command_id});
  if (command.kind == msg::CommandKind::kStop) {
    // The running command is identified by its id alone: a stop is never ignored for a
    // mismatching request id.
    if (running != 0 && command.command_id == running) return {Verdict::kStop, {}};
    if (seen) return {Verdict::kResend, {}};
    return {Verdict::kCancelUnknown, "stopped before it was started"};
  }
  if (seen) return {Verdict::kResend, {}};
  if (running != 0) {
    return {Verdict::kReject, fmt::format("busy with command {}", running)};
  }
  if (std::find(actions.begin(), actions.end(), command.action) == actions.end()) {
    return {Verdict::kReject, fmt::format("unknown action '{}' (this agent executes: {})",
                                          command.action, fmt::join(actions, ", "))};
  }
  return {Verdict::kExecute, {}};
}

void CommandLedger::record(const msg::StepResult& result) {
  Key key{result.request_id, result.command_id};
  auto [it, inserted] = latest_.insert_or_assign(key, result);
  if (!inserted) return;
  order_.push_back(std::move(key));
  while (order_.size() > capacity_) {
    latest_.erase(order_.front());
    order_.pop_front();
  }
}

const msg::StepResult* CommandLedger::latest(const std::string& request_id,
                                             uint64_t command_id) const {
  auto it = latest_.find({request_id, command_id});
  return it == latest_.end() ? nullptr : &it->second;
}

}  // namespace kvp::drivers
