#pragma once
// The agent runtime: one (robot, role) instance of the step protocol (idl/README.md "A step",
// "Agents' heartbeat") over DDS, executing through a Backend (drivers/backend.h).
//
//   auto participant = kvp::dds::Participant::create({.domain_id = 0}).value();
//   MyArm arm;
//   auto agent = kvp::drivers::Agent::create(
//       {.robot_id = "robotino1", .role = kvp::msg::Role::kArm}, participant, arm).value();
//   // from a signal thread: agent->request_shutdown();
//   agent->run();  // returns after shutdown; the AgentStatus instance is disposed
//
// What the runtime does, so a backend need not:
// - reads StepCommand, keeps the samples of its own (robot_id, role) instance, ignores others;
// - a new command id: STEP_ACCEPTED, then STEP_RUNNING (progress) at once and every heartbeat,
//   then STEP_SUCCEEDED (with the sensing outcome) / STEP_FAILED (reason) / STEP_CANCELED;
//   STEP_REJECTED (reason) when busy with another command or when the action is unknown;
// - a command seen before (execute, stop or query): writes its latest result again, runs
//   nothing; commands are named by (server incarnation, command id), so a restarted server is
//   never answered from its predecessor's entries;
// - COMMAND_QUERY for a command never seen: REJECTED "never received", remembered so that it
//   never runs later; an EXECUTE addressed to another run of this agent is REJECTED;
// - COMMAND_STOP for the running command: asks the backend to stop (stop token);
// - heartbeats AgentStatus every heartbeat period with its run's incarnation, state, current
//   and last ended command, progress and actions; on shutdown stops a running step, writes
//   AGENT_SHUTDOWN and disposes its AgentStatus instance.
// All DDS work happens on the thread calling run() (a waitset loop, no listeners); the backend
// runs on a worker thread the runtime owns.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "drivers/backend.h"
#include "drivers/command_ledger.h"
#include "drivers/error.h"
#include "drivers/role.h"
#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "idl/msg/topics.h"

namespace kvp::drivers {

struct AgentConfig {
  std::string robot_id;
  msg::Role role = msg::Role::kNone;
  /// Period of AgentStatus heartbeats and of RUNNING progress reports.
  std::chrono::nanoseconds heartbeat_period =
      std::chrono::nanoseconds(static_cast<int64_t>(msg::kHeartbeatPeriod * 1e9));
  /// AUTOMATIC liveliness lease offered on AgentStatus (seconds): a server declares the agent
  /// lost this long after its process stops. Raise it on a loaded machine.
  double liveliness_lease = msg::kAgentLease;
  /// When not empty, one JSON line per step this agent starts executing is appended here
  /// (incarnation, command id, request, revision, step, action, arguments): the evidence that
  /// no step ran twice.
  std::string execution_log;
};

/// Thread safety: run() from one thread; request_shutdown() from any thread. Not movable (its
/// worker thread refers to it): create() returns it by unique_ptr.
class Agent {
 public:
  /// Creates the readers and writers on `participant`, which must outlive the agent, as must
  /// `backend`.
  static Result<std::unique_ptr<Agent>> create(AgentConfig config,
                                               const dds::Participant& participant,
                                               Backend& backend);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// Serves commands until request_shutdown(); then shuts down cleanly (see above). An error
  /// only when DDS fails.
  Result<void> run();

  /// Makes run() return after a clean shutdown. Callable from any thread, also before run().
  void request_shutdown();

 private:
  Agent(AgentConfig config, Backend& backend, dds::Reader<msg::StepCommand> commands,
        dds::Writer<msg::StepResult> results, dds::Writer<msg::AgentStatus> status,
        dds::WaitSet waitset);

  void handle_command(const msg::StepCommand& command);
  void log_execution(const msg::StepCommand& command);
  void start(const msg::StepCommand& command);
  void finish_if_done();
  void stop_running(const std::string& why);
  void heartbeat(msg::AgentState state);
  void publish(msg::StepResult result);
  msg::StepResult result_for(CommandLedger::Id id, msg::StepState state) const;

  AgentConfig config_;
  Backend& backend_;
  std::vector<std::string> actions_;
  dds::Reader<msg::StepCommand> commands_;
  dds::Writer<msg::StepResult> results_;
  dds::Writer<msg::AgentStatus> status_;
  dds::WaitSet waitset_;
  CommandLedger ledger_;

  std::atomic<bool> shutdown_{false};
  const uint64_t incarnation_;  // random, nonzero: this run of the agent
  std::optional<msg::StepResult> last_ended_;
  std::FILE* execution_log_ = nullptr;

  // The running step (loop thread only, except the fields marked).
  struct Running {
    CommandLedger::Id id;
    std::string request_id;
    uint32_t step_id = 0;
  };
  std::optional<Running> running_;
  std::atomic<float> progress_{0};  // written by the worker
  std::mutex done_mutex_;
  std::optional<StepOutcome> done_;  // set by the worker under done_mutex_
  std::jthread worker_;
};

}  // namespace kvp::drivers
