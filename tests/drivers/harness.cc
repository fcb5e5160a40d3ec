#include "harness.h"

#include <thread>

namespace kvp::test {

using namespace std::chrono_literals;

bool is_final(msg::StepState s) {
  return s == msg::StepState::kSucceeded || s == msg::StepState::kFailed ||
         s == msg::StepState::kCanceled || s == msg::StepState::kRejected;
}

std::optional<ChildProcess> start_sim(uint32_t domain, const std::string& scenario) {
  auto p = ChildProcess::spawn(
      {sim_path(), "--domain-id", std::to_string(domain), "--scenario", scenario});
  if (!p || !p->wait_for_line("kvp-sim ready", 20s)) return std::nullopt;
  return p;
}

std::optional<ChildProcess> start_agent(uint32_t domain, const std::string& robot,
                                        const std::string& role, const std::string& scenario,
                                        double speed, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {agent_path(),
                                   "--domain-id",
                                   std::to_string(domain),
                                   "--robot",
                                   robot,
                                   "--role",
                                   role,
                                   "--scenario",
                                   scenario,
                                   "--speed",
                                   std::to_string(speed)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto p = ChildProcess::spawn(argv);
  if (!p || !p->wait_for_line("kvp-agent ready", 20s)) return std::nullopt;
  return p;
}

StepBench::StepBench(uint32_t domain)
    : participant_(dds::Participant::create({.domain_id = domain}).value()),
      commands_(dds::Writer<msg::StepCommand>::create(participant_).value()),
      results_(dds::Reader<msg::StepResult>::create(participant_).value()),
      status_(dds::Reader<msg::AgentStatus>::create(participant_).value()),
      world_(dds::Reader<msg::WorldState>::create(participant_).value()) {}

bool StepBench::wait_for_agent(const std::string& robot, msg::Role role,
                               std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  bool heard = false;
  while (std::chrono::steady_clock::now() < end) {
    for (auto& s : take_all(status_)) {
      if (s.info.valid_data && s.data.robot_id == robot && s.data.role == role) heard = true;
    }
    // Its heartbeat reached us; our commands must reach it and its results us.
    if (heard && commands_.matched_readers().value_or(0) >= 1 &&
        results_.matched_writers().value_or(0) >= 1) {
      return true;
    }
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

msg::StepCommand StepBench::command(const std::string& robot, msg::Role role, uint64_t id,
                                    const std::string& action,
                                    std::vector<std::string> args) const {
  msg::StepCommand c;
  c.robot_id = robot;
  c.role = role;
  c.command_id = id;
  c.kind = msg::CommandKind::kExecute;
  c.request_id = "test-request";
  c.revision = 1;
  c.step_id = static_cast<uint32_t>(id);
  c.action = action;
  c.arguments = std::move(args);
  return c;
}

bool StepBench::stop(const std::string& robot, msg::Role role, uint64_t id) {
  auto c = command(robot, role, id, "");
  c.kind = msg::CommandKind::kStop;
  return send(c);
}

void StepBench::pump() {
  for (auto& s : take_all(results_)) {
    if (s.info.valid_data) pending_.push_back(std::move(s.data));
  }
}

std::vector<msg::StepResult> StepBench::results_until(uint64_t id, msg::StepState state,
                                                      std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::vector<msg::StepResult> out;
  while (std::chrono::steady_clock::now() < end) {
    pump();
    for (size_t i = 0; i < pending_.size();) {
      if (pending_[i].command_id != id) {
        ++i;
        continue;
      }
      out.push_back(pending_[i]);
      pending_.erase(pending_.begin() + static_cast<long>(i));
      if (out.back().state == state) return out;
    }
    std::this_thread::sleep_for(2ms);
  }
  return {};
}

std::vector<msg::StepResult> StepBench::results_until_final(uint64_t id,
                                                            std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::vector<msg::StepResult> out;
  while (std::chrono::steady_clock::now() < end) {
    pump();
    for (size_t i = 0; i < pending_.size();) {
      if (pending_[i].command_id != id) {
        ++i;
        continue;
      }
      out.push_back(pending_[i]);
      pending_.erase(pending_.begin() + static_cast<long>(i));
      if (is_final(out.back().state)) return out;
    }
    std::this_thread::sleep_for(2ms);
  }
  return out;
}

std::vector<msg::StepResult> StepBench::results_for(uint64_t id, std::chrono::milliseconds window) {
  const auto end = std::chrono::steady_clock::now() + window;
  std::vector<msg::StepResult> out;
  while (std::chrono::steady_clock::now() < end) {
    pump();
    for (size_t i = 0; i < pending_.size();) {
      if (pending_[i].command_id != id) {
        ++i;
        continue;
      }
      out.push_back(pending_[i]);
      pending_.erase(pending_.begin() + static_cast<long>(i));
    }
    std::this_thread::sleep_for(2ms);
  }
  return out;
}

}  // namespace kvp::test
