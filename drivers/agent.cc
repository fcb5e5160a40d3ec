#include "drivers/agent.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <unistd.h>

#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <spdlog/spdlog.h>

#include "idl/msg/incarnation.h"
#include "idl/msg/time.h"
#include "idl/msg/validate.h"

namespace kvp::drivers {
namespace {

constexpr intptr_t kCommandsToken = 1;

const char* state_name(msg::StepState s) {
  switch (s) {
    case msg::StepState::kAccepted:
      return "ACCEPTED";
    case msg::StepState::kRunning:
      return "RUNNING";
    case msg::StepState::kSucceeded:
      return "SUCCEEDED";
    case msg::StepState::kFailed:
      return "FAILED";
    case msg::StepState::kCanceled:
      return "CANCELED";
    case msg::StepState::kRejected:
      return "REJECTED";
  }
  return "?";
}

}  // namespace

Result<std::unique_ptr<Agent>> Agent::create(AgentConfig config,
                                             const dds::Participant& participant,
                                             Backend& backend) {
  if (config.robot_id.empty()) return std::unexpected(Error{"agent: empty robot id"});
  if (config.role == msg::Role::kNone) return std::unexpected(Error{"agent: no role"});
  if (config.heartbeat_period <= std::chrono::nanoseconds::zero()) {
    return std::unexpected(Error{"agent: heartbeat period must be positive"});
  }
  const auto dds_error = [](const dds::Error& e) { return std::unexpected(Error{e.message}); };
  auto commands = dds::Reader<msg::StepCommand>::create(participant);
  if (!commands) return dds_error(commands.error());
  auto results = dds::Writer<msg::StepResult>::create(participant);
  if (!results) return dds_error(results.error());
  if (!(config.liveliness_lease > 0)) {
    return std::unexpected(Error{"agent: liveliness lease must be positive"});
  }
  auto status_qos = msg::Topic<msg::AgentStatus>::qos();
  status_qos.liveliness_lease = config.liveliness_lease;
  auto status = dds::Writer<msg::AgentStatus>::create(participant, status_qos);
  if (!status) return dds_error(status.error());
  auto waitset = dds::WaitSet::create(participant);
  if (!waitset) return dds_error(waitset.error());
  if (auto ok = waitset->attach_reader(commands->handle(), kCommandsToken); !ok) {
    return dds_error(ok.error());
  }
  return std::unique_ptr<Agent>(new Agent(std::move(config), backend, std::move(*commands),
                                          std::move(*results), std::move(*status),
                                          std::move(*waitset)));
}

Agent::Agent(AgentConfig config, Backend& backend, dds::Reader<msg::StepCommand> commands,
             dds::Writer<msg::StepResult> results, dds::Writer<msg::AgentStatus> status,
             dds::WaitSet waitset)
    : config_(std::move(config)),
      backend_(backend),
      actions_(backend.actions()),
      commands_(std::move(commands)),
      results_(std::move(results)),
      status_(std::move(status)),
      waitset_(std::move(waitset)),
      incarnation_(msg::random_incarnation()) {
  if (!config_.execution_log.empty()) {
    execution_log_ = std::fopen(config_.execution_log.c_str(), "a");
    if (execution_log_ == nullptr) {
      spdlog::error("agent: cannot append to the execution log {}", config_.execution_log);
    }
  }
}

Agent::~Agent() {
  // A step still running (run() never called or failed) is stopped before members go away.
  if (worker_.joinable()) {
    worker_.request_stop();
    worker_.join();
  }
  if (execution_log_ != nullptr) std::fclose(execution_log_);
}

void Agent::request_shutdown() {
  shutdown_ = true;
  waitset_.wake();
}

Result<void> Agent::run() {
  using Clock = std::chrono::steady_clock;
  const auto period = config_.heartbeat_period;
  auto next_beat = Clock::now();
  spdlog::info("agent {}/{}: run {:016x} serving actions [{}]", config_.robot_id,
               role_name(config_.role), incarnation_, fmt::join(actions_, ", "));
  while (!shutdown_) {
    const auto left =
        std::max(std::chrono::nanoseconds::zero(),
                 std::chrono::duration_cast<std::chrono::nanoseconds>(next_beat - Clock::now()));
    auto woke = waitset_.wait(left);
    if (!woke) return std::unexpected(Error{woke.error().message});
    waitset_.reset_wake();
    finish_if_done();
    auto samples = commands_.take();
    if (!samples) return std::unexpected(Error{samples.error().message});
    for (const auto& s : *samples) {
      if (!s.info.valid_data) continue;
      if (s.data.robot_id != config_.robot_id || s.data.role != config_.role) continue;
      handle_command(s.data);
    }
    if (Clock::now() >= next_beat) {
      if (running_) publish(result_for(running_->id, msg::StepState::kRunning));
      heartbeat(running_ ? msg::AgentState::kBusy : msg::AgentState::kIdle);
      next_beat += period;
      // After a stall (a loaded machine) beat from now on rather than in a burst.
      if (next_beat < Clock::now()) next_beat = Clock::now() + period;
    }
  }
  spdlog::info("agent {}/{}: shutting down", config_.robot_id, role_name(config_.role));
  stop_running("agent shutting down");
  heartbeat(msg::AgentState::kShutdown);
  msg::AgentStatus key;
  key.robot_id = config_.robot_id;
  key.role = config_.role;
  if (auto ok = status_.dispose(key); !ok) return std::unexpected(Error{ok.error().message});
  return {};
}

void Agent::handle_command(const msg::StepCommand& command) {
  std::optional<CommandLedger::Id> running;
  if (running_) running = running_->id;
  const CommandLedger::Id id{command.incarnation, command.command_id};
  const auto decision = ledger_.decide(command, running, actions_, incarnation_);
  switch (decision.verdict) {
    case CommandLedger::Verdict::kExecute:
      log_execution(command);
      start(command);
      return;
    case CommandLedger::Verdict::kResend: {
      spdlog::debug("agent: command {} seen before: re-sending its latest result",
                    command.command_id);
      msg::StepResult again = *ledger_.latest(id);
      again.stamp = msg::now();
      (void)results_.write(again);
      return;
    }
    case CommandLedger::Verdict::kReject:
    case CommandLedger::Verdict::kCancelUnknown:
    case CommandLedger::Verdict::kUnknownQuery: {
      const auto state = decision.verdict == CommandLedger::Verdict::kCancelUnknown
                             ? msg::StepState::kCanceled
                             : msg::StepState::kRejected;
      auto r = result_for(id, state);
      r.request_id = command.request_id;
      r.step_id = command.step_id;
      r.reason = decision.reason;
      spdlog::info("agent: command {} ({}) {}: {}", command.command_id,
                   msg::excerpt(command.action, 32),
                   state == msg::StepState::kRejected ? "rejected" : "canceled", decision.reason);
      publish(std::move(r));
      return;
    }
    case CommandLedger::Verdict::kStop:
      spdlog::info("agent: stop requested for command {}", command.command_id);
      worker_.request_stop();
      return;
  }
}

void Agent::start(const msg::StepCommand& command) {
  // The previous worker has finished (running_ was empty); join it before reusing the slot.
  if (worker_.joinable()) worker_.join();
  running_ =
      Running{{command.incarnation, command.command_id}, command.request_id, command.step_id};
  progress_ = 0;
  {
    std::lock_guard lock(done_mutex_);
    done_.reset();
  }
  spdlog::info("agent: command {} accepted: {}({})", command.command_id, command.action,
               fmt::join(command.arguments, ", "));
  publish(result_for(running_->id, msg::StepState::kAccepted));
  publish(result_for(running_->id, msg::StepState::kRunning));
  heartbeat(msg::AgentState::kBusy);
  StepRequest step{command.command_id, command.incarnation, command.request_id, command.step_id,
                   command.action,     command.arguments,   command.motion,     command.depends_on};
  worker_ = std::jthread([this, step = std::move(step)](std::stop_token stop) {
    const ProgressFn progress = [this](float p) {
      progress_ = std::clamp(std::isfinite(p) ? p : 0.0f, 0.0f, 1.0f);
    };
    StepOutcome outcome;
    try {
      outcome = backend_.execute(step, progress, stop);
    } catch (const std::exception& e) {
      outcome = StepOutcome::failed(fmt::format("backend error: {}", e.what()));
    }
    {
      std::lock_guard lock(done_mutex_);
      done_ = std::move(outcome);
    }
    waitset_.wake();
  });
}

void Agent::finish_if_done() {
  if (!running_) return;
  std::optional<StepOutcome> outcome;
  {
    std::lock_guard lock(done_mutex_);
    outcome = std::move(done_);
    done_.reset();
  }
  if (!outcome) return;
  if (worker_.joinable()) worker_.join();
  msg::StepState state = msg::StepState::kSucceeded;
  switch (outcome->status) {
    case StepOutcome::Status::kSucceeded:
      state = msg::StepState::kSucceeded;
      break;
    case StepOutcome::Status::kFailed:
      state = msg::StepState::kFailed;
      break;
    case StepOutcome::Status::kCanceled:
      state = msg::StepState::kCanceled;
      break;
  }
  auto r = result_for(running_->id, state);
  if (state == msg::StepState::kSucceeded) {
    r.progress = 1;
    r.effect = std::move(outcome->effect);
  }
  r.outcome = std::move(outcome->outcome);
  r.reason = std::move(outcome->reason);
  spdlog::info("agent: command {} ended {}{}{}", r.command_id, state_name(state),
               r.reason.empty() ? "" : ": ", r.reason);
  running_.reset();
  last_ended_ = r;
  publish(std::move(r));
  heartbeat(msg::AgentState::kIdle);
}

void Agent::stop_running(const std::string& why) {
  if (!running_) return;
  worker_.request_stop();
  if (worker_.joinable()) worker_.join();
  {
    // A step that ended on its own just now keeps its own result; one that was stopped says why.
    std::lock_guard lock(done_mutex_);
    if (done_ && done_->status == StepOutcome::Status::kCanceled) done_->reason = why;
  }
  finish_if_done();
}

void Agent::heartbeat(msg::AgentState state) {
  msg::AgentStatus s;
  s.robot_id = config_.robot_id;
  s.role = config_.role;
  s.state = state;
  s.agent_incarnation = incarnation_;
  s.current_incarnation = running_ ? running_->id.incarnation : 0;
  s.current_command_id = running_ ? running_->id.command_id : 0;
  if (last_ended_) {
    s.last_incarnation = last_ended_->incarnation;
    s.last_command_id = last_ended_->command_id;
    s.last_state = last_ended_->state;
  }
  s.progress = running_ ? progress_.load() : 0.0f;
  s.actions = actions_;
  s.heartbeat_period = std::chrono::duration<double>(config_.heartbeat_period).count();
  s.stamp = msg::now();
  if (auto ok = status_.write(s); !ok) spdlog::warn("agent: heartbeat: {}", ok.error().message);
}

void Agent::publish(msg::StepResult result) {
  result.stamp = msg::now();
  if (auto ok = results_.write(result); !ok) {
    spdlog::warn("agent: step result of command {}: {}", result.command_id, ok.error().message);
  }
  ledger_.record(result);
}

void Agent::log_execution(const msg::StepCommand& c) {
  if (execution_log_ == nullptr) return;
  // robot and role name the agent when several agents of a process share one log file.
  const nlohmann::json line = {
      {"robot", config_.robot_id},
      {"role", role_name(config_.role)},
      {"agent_incarnation", fmt::format("{:016x}", incarnation_)},
      {"incarnation", fmt::format("{:016x}", c.incarnation)},
      {"command_id", c.command_id},
      {"request_id", c.request_id},
      {"revision", c.revision},
      {"step_id", c.step_id},
      {"action", c.action},
      {"arguments", c.arguments},
  };
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // One write(2) per line on an O_APPEND descriptor (fopen "a"), not stdio's buffer-sized
  // pieces: agents of one process (or several processes) sharing the file never interleave
  // within a line.
  const std::string record = text + "\n";
  if (::write(::fileno(execution_log_), record.data(), record.size()) !=
      static_cast<ssize_t>(record.size())) {
    spdlog::error("agent: short write to the execution log {}", config_.execution_log);
  }
}

msg::StepResult Agent::result_for(CommandLedger::Id id, msg::StepState state) const {
  msg::StepResult r;
  r.robot_id = config_.robot_id;
  r.role = config_.role;
  r.incarnation = id.incarnation;
  r.command_id = id.command_id;
  r.agent_incarnation = incarnation_;
  r.state = state;
  if (running_ && running_->id == id) {
    r.request_id = running_->request_id;
    r.step_id = running_->step_id;
    r.progress = progress_.load();
  }
  return r;
}

}  // namespace kvp::drivers
