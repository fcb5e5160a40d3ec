#pragma once
// The execution engine: every request's state machine, from ACCEPTED to exactly one terminal
// state. It does no I/O and owns no thread: the DDS shell feeds it events (requests, cancels,
// plans from the worker pool, step results, heartbeats, lost agents, clock ticks) on one thread,
// and it answers through an Outbox. That keeps it testable without DDS and free of races.
//
// Guarantees:
// - every request ends in exactly one terminal state with a reason (SUCCEEDED, FAILED,
//   CANCELED, ABORTED), and a re-delivered request id is not started again;
// - a step is sent with one command_id; re-sending (when no acknowledgement came) re-uses it,
//   so an agent never runs a step twice; a new command id is used only for a new step;
// - no fixed guess of a step's duration: a running step is supervised through its agent's
//   liveliness and heartbeat; only the acknowledgement and a stop have bounded waits;
// - a failed step, a lost agent, or a world state that contradicts the knowledge before the
//   next step (Outbox::world_contradiction) triggers replanning from the executed history (bounded
//   attempts, each a new plan revision), or FAILED when no attempt is left.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

#include "server/engine/agent_registry.h"
#include "server/engine/outbox.h"

namespace kvp::server {

struct EngineConfig {
  double ack_timeout = 1.0;        ///< s without STEP_ACCEPTED before the command is re-sent
  int max_resends = 5;             ///< re-sends of one command before the step fails
  double agent_stale_after = 2.0;  ///< s without a heartbeat before an agent counts as lost
  double idle_grace = 1.0;         ///< s an agent may report idle while running our step
  double stop_timeout = 3.0;       ///< s to wait for an agent to confirm a stop
  double robot_wait = 5.0;         ///< s to wait for a requested robot's agents to appear
  uint32_t default_max_replans = 3;
  size_t finished_kept = 1000;  ///< finished requests remembered (duplicate detection)
};

class Engine {
 public:
  using Clock = std::chrono::steady_clock;
  using TimePoint = Clock::time_point;

  /// `known_robots`: robots of the configuration (others are accepted once their agents appear).
  Engine(Outbox& outbox, EngineConfig config, std::vector<std::string> known_robots = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  void on_request(const msg::PlanRequest& request, TimePoint now);
  void on_cancel(const msg::Cancel& cancel, TimePoint now);
  void on_plan(PlanJobResult result, TimePoint now);
  void on_step_result(const msg::StepResult& result, TimePoint now);
  void on_agent_status(const msg::AgentStatus& status, TimePoint now);
  void on_agent_lost(const std::string& robot, msg::Role role, TimePoint now);
  void on_tick(TimePoint now);
  /// Ends every unfinished request in ABORTED (server shutdown).
  void abort_all(const std::string& reason, TimePoint now);

  size_t active_requests() const { return active_.size(); }
  size_t finished_requests() const { return finished_order_.size(); }
  /// The latest status of a request, active or finished.
  std::optional<msg::ExecutionStatus> status(const std::string& request_id) const;
  /// Remembers a request finished before (by an earlier run of the server: the journal), so
  /// that it is not started again when its request is delivered again. Ignored for a request
  /// that is active.
  void remember_finished(const msg::ExecutionStatus& status);
  const AgentRegistry& agents() const { return agents_; }

 private:
  struct Record;

  Record* find_active(const std::string& request_id);
  /// Remembers a finished request's status, the last `finished_kept` of them.
  void keep_finished(const msg::ExecutionStatus& status);
  void start_planning(Record& r, TimePoint now);
  void start_execution(Record& r, TimePoint now);
  void dispatch(Record& r, uint32_t node, TimePoint now);
  void send_current(Record& r, TimePoint now);
  msg::StepCommand command_for(const Record& r, msg::CommandKind kind) const;
  void step_succeeded(Record& r, const msg::StepResult& result, TimePoint now);
  void step_failed(Record& r, const std::string& reason, bool can_replan, TimePoint now);
  void finish(Record& r, msg::RequestState state, const std::string& reason);
  void publish(Record& r);
  std::optional<std::string> choose_robot(const Record& r, TimePoint now, bool* wait) const;

  Outbox& out_;
  EngineConfig config_;
  std::vector<std::string> known_robots_;
  AgentRegistry agents_;
  uint64_t next_command_id_ = 1;
  std::map<std::string, std::unique_ptr<Record>> active_;
  std::unordered_map<uint64_t, std::string> command_owner_;  // command id -> request id
  std::map<std::string, std::string> robot_holder_;          // robot -> executing request
  std::unordered_map<std::string, msg::ExecutionStatus> finished_;
  std::deque<std::string> finished_order_;
};

}  // namespace kvp::server
