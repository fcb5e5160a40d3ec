#pragma once
// The execution engine: every request's state machine, from ACCEPTED to exactly one terminal
// state. It does no I/O and owns no thread: the DDS shell feeds it events (requests, cancels,
// plans from the worker pool, step results, heartbeats, lost agents, clock ticks) on one thread,
// and it answers through an Outbox. That keeps it testable without DDS and free of races.
//
// Guarantees:
// - a request is named by (client_id, request_id); every request ends in exactly one terminal
//   state with a reason (SUCCEEDED, FAILED, CANCELED, ABORTED); a re-delivered request (same
//   content) is not started again, and a different request under a name already used is
//   refused with a reason, never answered with the earlier request's outcome;
// - a command is named by (incarnation, command_id): `incarnation` is random per engine (per
//   server run), so no agent answers a command of this run from an entry of an earlier one;
// - a step is sent with one command id; re-sending (no acknowledgement yet) re-uses it, so an
//   agent never runs a step twice. A result that is late is retrieved (COMMAND_QUERY, same
//   id), never re-executed: a step fails only on evidence (the agent says so, says it never
//   received the command, restarted, or its liveliness is lost), and a step that may have
//   run is never re-sent under a new id;
// - each command lists the world effects of the steps executed before it (depends_on), so an
//   agent acting on the world waits until its view includes them;
// - no fixed guess of a step's duration: a running step is supervised through its agent's
//   liveliness and heartbeat; only the acknowledgement and a stop have bounded waits;
// - a failed step, a lost agent, or a world state that contradicts the knowledge before the
//   next step (Outbox::world_contradiction) triggers replanning from the executed history
//   (bounded attempts with growing back-off, each a new plan revision; the same step failing
//   the same way twice ends the request), or FAILED when no attempt is left.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

#include "server/engine/agent_registry.h"
#include "server/engine/dispatch.h"
#include "server/engine/outbox.h"

namespace kvp::server {

/// Supervision settings (server.yaml `supervision:`; seconds). The defaults suit an idle
/// machine on loopback; on a loaded one raise agent_stale_after with the agents' lease.
struct EngineConfig {
  double ack_timeout = 1.0;        ///< s without STEP_ACCEPTED before the command is re-sent
  int max_resends = 5;             ///< re-sends of one command before asking whether it arrived
  double query_period = 1.0;       ///< s between COMMAND_QUERYs for a result not yet received
  double agent_stale_after = 2.0;  ///< s without a heartbeat before an agent counts as lost
  double idle_grace = 1.0;         ///< s an agent may report not running our step before the
                                   ///< server asks it for the step's result
  double stop_timeout = 3.0;       ///< s to wait for an agent to confirm a stop
  double robot_wait = 5.0;         ///< s to wait for a requested robot's agents to appear
  double lost_agent_wait = 1.0;    ///< s a step whose agent was lost waits for it to come back
                                   ///< (then the server asks what became of the step)
  double replan_backoff = 0.5;     ///< s before the first replanning, doubled for each next one
  uint32_t default_max_replans = 3;
  size_t finished_kept = 1000;  ///< finished requests remembered (duplicate detection)
  uint64_t incarnation = 0;     ///< this server run's id; 0: a random one
};

/// A request's name: the client and the id it chose.
struct RequestKey {
  std::string client_id, request_id;
  auto operator<=>(const RequestKey&) const = default;
};

/// A request key as one string (slot ring, journal, request origins): the two parts joined by
/// a byte that neither holds in practice, so distinct clients' equal request ids stay distinct.
inline std::string to_string(const RequestKey& key) {
  return key.client_id + '\x1f' + key.request_id;
}

/// Whether the status names a command in flight whose step has its entry open in the executed
/// list: what Engine::adopt trusts as a step that may be running. Adopt those first, so that a
/// status out of step with its request cannot take their command or robot.
bool has_step_in_flight(const msg::ExecutionStatus& status);

class Engine {
 public:
  using Clock = std::chrono::steady_clock;
  using TimePoint = Clock::time_point;

  /// `known_robots`: robots of the configuration (others are accepted once their agents appear).
  Engine(Outbox& outbox, EngineConfig config, std::vector<std::string> known_robots = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// This engine's incarnation (the server run's id every command carries).
  uint64_t incarnation() const { return incarnation_; }

  void on_request(const msg::PlanRequest& request, TimePoint now);
  /// Answers a request without running it: PLAN_INVALID and FAILED with `reason`, remembered
  /// as finished (a re-delivery of it is not answered again as new).
  void refuse(const msg::PlanRequest& request, const std::string& reason);
  void on_cancel(const msg::Cancel& cancel, TimePoint now);
  void on_plan(PlanJobResult result, TimePoint now);
  void on_step_result(const msg::StepResult& result, TimePoint now);
  void on_agent_status(const msg::AgentStatus& status, TimePoint now);
  void on_agent_lost(const std::string& robot, msg::Role role, TimePoint now);
  void on_tick(TimePoint now);
  /// Resumes a request an earlier server run was executing (a standby taking over, or this
  /// server restarted with its journal) from its last status: its executed history, sensing
  /// outcomes, world effects, robot and slot. The command it had in flight is asked about
  /// (COMMAND_QUERY under that run's id), never re-sent: the agent's answer says whether the
  /// step ran. With `plan` of the status's revision execution continues on it (clients keep
  /// following the same plan); without, the rest is replanned from the history. A request
  /// already known (active or finished) is left alone.
  void adopt(const msg::PlanRequest& request, const msg::ExecutionStatus& status,
             std::optional<msg::Plan> plan, TimePoint now);
  /// Ends every unfinished request in ABORTED (server shutdown).
  void abort_all(const std::string& reason, TimePoint now);

  size_t active_requests() const { return active_.size(); }
  size_t finished_requests() const { return finished_order_.size(); }
  /// The latest status of a request, active or finished.
  std::optional<msg::ExecutionStatus> status(const RequestKey& key) const;
  /// Remembers a request finished before (by an earlier run of the server: the journal), so
  /// that it is not started again when its request is delivered again. Ignored for a request
  /// that is active.
  void remember_finished(const msg::ExecutionStatus& status, uint64_t fingerprint = 0);
  /// The content fingerprint of a request (active or finished; 0 if unknown): what tells a
  /// re-delivery from a different request under the same name. The journal keeps it.
  uint64_t fingerprint(const RequestKey& key) const;
  const AgentRegistry& agents() const { return agents_; }
  /// The request of an active request (nullptr when not active): what the journal keeps.
  const msg::PlanRequest* request(const RequestKey& key) const;

 private:
  struct Record;

  Record* find_active(const RequestKey& key);
  void refuse_reused_id(const msg::PlanRequest& request, const msg::ExecutionStatus& earlier);
  void query_result(Record& r, TimePoint now);
  /// The current step's entry in ExecutionStatus.executed: opened when its command is first
  /// sent, closed with its result.
  void open_executed(Record& r);
  void close_executed(Record& r, msg::NodeState state, const msg::Outcome& outcome);
  /// A resumed request about to send a step to `agent`: if the agent's heartbeat names a
  /// command of an earlier run nobody here knows, ask about it first (true: asked).
  bool probe_unknown_command(Record& r, const AgentInfo& agent, TimePoint now);
  /// An adopted step the agent reports it never ran: send it again under this run's id.
  void resume_unrun_step(Record& r, const std::string& why, TimePoint now);
  void replan_or_fail(Record& r, const std::string& reason, TimePoint now);
  /// The agent of `r`'s step was lost and has not come back within lost_agent_wait.
  void give_up_lost_step(Record& r, TimePoint now);
  /// Remembers a finished request's status, the last `finished_kept` of them.
  void keep_finished(const msg::ExecutionStatus& status, uint64_t fingerprint);
  void start_planning(Record& r, TimePoint now);
  void start_execution(Record& r, TimePoint now);
  void dispatch(Record& r, uint32_t node, TimePoint now);
  void send_current(Record& r, TimePoint now);
  msg::StepCommand command_for(const Record& r, msg::CommandKind kind) const;
  void step_succeeded(Record& r, const msg::StepResult& result, TimePoint now);
  /// `signature`: what makes two failures "the same" across revisions (the action, its
  /// arguments and the agent's reason, without step ids); empty: the reason.
  void step_failed(Record& r, const std::string& reason, bool can_replan, TimePoint now,
                   const std::string& signature = "");
  void finish(Record& r, msg::RequestState state, const std::string& reason);
  void publish(Record& r);
  // The cheapest able robot for `r` by dispatch.h's cost (among the robots it names, else
  // every robot seen), with whether it is busy and how many wait ahead; nullopt when none is
  // able (`*wait`: keep waiting for one, within supervision.robot_wait).
  std::optional<dispatch::Candidate> choose_robot(const Record& r, TimePoint now, bool* wait) const;
  // The plan's nodes left to dispatch name the robot now executing them; republished if changed.
  void name_dispatched_robot(Record& r);

  Outbox& out_;
  EngineConfig config_;
  std::vector<std::string> known_robots_;
  AgentRegistry agents_;
  uint64_t incarnation_;
  uint64_t next_command_id_ = 1;
  std::map<RequestKey, std::unique_ptr<Record>> active_;
  // (server incarnation, command id) -> request: this run's commands and, for resumed
  // requests, the earlier run's command in flight.
  std::map<std::pair<uint64_t, uint64_t>, RequestKey> command_owner_;
  std::map<std::string, RequestKey> robot_holder_;  // robot -> executing request
  // Requests with a plan waiting for a robot, per robot in arrival order (start_execution).
  dispatch::RobotQueues<RequestKey> robot_queues_;
  TimePoint queues_pruned_at_{};  // the on_tick time of the last pruning of robot_queues_
  struct Finished {
    msg::ExecutionStatus status;
    uint64_t fingerprint = 0;  // of the request's content; 0: unknown (from the journal)
  };
  std::map<RequestKey, Finished> finished_;
  std::deque<RequestKey> finished_order_;
};

}  // namespace kvp::server
