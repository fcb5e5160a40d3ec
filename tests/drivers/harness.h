#pragma once
// Test side of the step protocol: a participant that writes StepCommands and reads StepResults,
// AgentStatus and WorldState, and starts kvp-sim / kvp-agent processes on its domain.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "idl/dds/typed.h"
#include "process.h"

namespace kvp::test {

/// Takes every sample now available (empty on a DDS error). Returns by value: iterating
/// `reader.take().value()` directly would dangle.
template <class M>
std::vector<dds::Sample<M>> take_all(dds::Reader<M>& reader) {
  auto samples = reader.take();
  return samples ? std::move(*samples) : std::vector<dds::Sample<M>>{};
}

inline std::string agent_path() { return KVP_AGENT_EXE; }
inline std::string sim_path() { return KVP_SIM_EXE; }
inline std::string test_scenario() { return KVP_TEST_SCENARIO; }

/// Starts kvp-sim on `domain` with `scenario`; nullopt if it does not report ready.
std::optional<ChildProcess> start_sim(uint32_t domain, const std::string& scenario);
/// Starts kvp-agent (robot, role) on `domain` with `scenario` at `speed`, plus `extra` options.
std::optional<ChildProcess> start_agent(uint32_t domain, const std::string& robot,
                                        const std::string& role, const std::string& scenario,
                                        double speed = 4.0,
                                        const std::vector<std::string>& extra = {});

class StepBench {
 public:
  explicit StepBench(uint32_t domain);

  /// Waits until the agent (robot, role) heartbeats and our command writer matches it.
  bool wait_for_agent(const std::string& robot, msg::Role role, std::chrono::milliseconds timeout);

  msg::StepCommand command(const std::string& robot, msg::Role role, uint64_t id,
                           const std::string& action, std::vector<std::string> args = {}) const;
  bool send(const msg::StepCommand& c) { return commands_.write(c).has_value(); }
  bool stop(const std::string& robot, msg::Role role, uint64_t id);

  /// Results of `id` received until one is in a final state (or timeout), in arrival order.
  std::vector<msg::StepResult> results_until_final(uint64_t id, std::chrono::milliseconds timeout);
  /// Results of `id` received within `window`.
  std::vector<msg::StepResult> results_for(uint64_t id, std::chrono::milliseconds window);
  /// Results of `id` until one with `state` arrives (included); empty on timeout.
  std::vector<msg::StepResult> results_until(uint64_t id, msg::StepState state,
                                             std::chrono::milliseconds timeout);
  /// The latest WorldState of `source` satisfying `pred` within the timeout.
  template <class Pred>
  std::optional<msg::WorldState> world_until(const std::string& source, Pred pred,
                                             std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      for (auto& s : take_all(world_)) {
        if (s.info.valid_data) latest_world_[s.data.source_id] = s.data;
      }
      auto it = latest_world_.find(source);
      if (it != latest_world_.end() && pred(it->second)) return it->second;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }

  dds::Participant& participant() { return participant_; }
  dds::Reader<msg::AgentStatus>& status() { return status_; }

 private:
  void pump();

  dds::Participant participant_;
  dds::Writer<msg::StepCommand> commands_;
  dds::Reader<msg::StepResult> results_;
  dds::Reader<msg::AgentStatus> status_;
  dds::Reader<msg::WorldState> world_;
  std::vector<msg::StepResult> pending_;  // received, not yet handed out
  std::map<std::string, msg::WorldState> latest_world_;
};

bool is_final(msg::StepState s);

}  // namespace kvp::test
