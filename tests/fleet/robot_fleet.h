#pragma once
// Many robots on one DDS domain, in real processes: a generated FORCE SENSING world with N
// robots (one kvp-agent process per robot hosting its arm and force roles) and M containers on
// the table `source`, kvp-sim, one or two kvp-server, the test's own client and on demand a
// `kvp monitor`. Each request moves one container (its own, so requests never contend for an
// object) to the table `target`; it names no robot, so the server's dispatcher picks one.
//
//   kvp::test::RobotFleet fleet({.domain = 120, .robots = 50, .containers = 50});
//   ASSERT_TRUE(fleet.start());                 // every agent seen, server discovered
//   auto r = fleet.request("r1", 1);            // moves container c1
//
// Every agent appends the steps it starts to dir()/exec-<robot>.jsonl (drivers/README.md);
// repeated_executions() counts steps started twice. Files live in a fresh folder under the
// system's temp dir, removed by the destructor. Thread safety: none; one thread drives it.

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "client/client.h"
#include "idl/dds/typed.h"
#include "process.h"

namespace kvp::test {

struct RobotFleetOptions {
  uint32_t domain = 0;
  int robots = 50;
  int containers = 50;  ///< c1..cM, one per request
  double speed = 200;   ///< simulated seconds per second
  int servers = 1;      ///< kvp-server processes (a second one is a standby, issue 14)
  /// Discovery/MaxAutoParticipantIndex for every process (0: the embedded default, 119).
  int max_participant_index = 0;
  /// Seconds: agents' liveliness lease; the server's agent_stale_after follows (+1 s).
  double agent_lease = 5;
  /// Seconds a step whose agent was lost waits for it to return (supervision.lost_agent_wait).
  double lost_agent_wait = 1;
  /// Robots stand on a grid beside the tables, r01 nearest (x 0, y 0, 0.5, ... in rows of 10
  /// going back 2 m); reversed: rN nearest and r01 farthest, so a dispatcher that ignored
  /// distance (and fell back to the robot id) would pick the farthest.
  bool nearest_last = false;
};

/// One step an agent started (its execution log line).
struct StartedStep {
  std::string robot, role, incarnation, request_id;
  uint64_t command_id = 0;
  uint32_t revision = 0, step_id = 0;
  std::string action;
};

/// A process's resident memory (VmRSS), KiB; nullopt once it is gone.
std::optional<long> rss_kib(pid_t pid);

class RobotFleet {
 public:
  explicit RobotFleet(RobotFleetOptions options);
  ~RobotFleet();
  RobotFleet(const RobotFleet&) = delete;
  RobotFleet& operator=(const RobotFleet&) = delete;

  const RobotFleetOptions& options() const { return options_; }
  const std::filesystem::path& dir() const { return dir_; }
  static std::string robot_name(int i);  ///< "r01".."rNN" (i from 1)

  /// Starts the servers, the simulator, every agent (and the monitor); true once the test has
  /// seen every agent's AgentStatus and the client has discovered a server. Waits `discovery`.
  bool start(std::chrono::seconds discovery = std::chrono::seconds(120));
  /// Seconds from the first agent's spawn until the test saw all N*2 agents (after start()).
  double agents_visible_after() const { return agents_visible_after_; }

  /// The (robot, role) agents the test's reader currently sees alive.
  std::set<std::pair<std::string, msg::Role>> visible_agents();

  /// Runs `kvp monitor <request_id>` (a display participant) until the fleet ends; true once
  /// it printed its first frame.
  bool start_monitor(const std::string& request_id);

  client::Client& client() { return *client_; }
  /// A plan-and-execute request moving container c<container> from `source` to `target`
  /// (`back`: from `target` to `source`), naming no robot.
  msg::PlanRequest request(const std::string& id, int container, bool back = false) const;

  /// Every process with its label ("server1", "sim", "agent r07", "monitor") and pid.
  std::vector<std::pair<std::string, pid_t>> processes() const;
  test::ChildProcess* server(int i);  ///< i from 0
  void kill_server(int i, int signal = 9);

  std::vector<StartedStep> started_steps() const;
  /// "request r3 rev 1 step 2 grasp x2" for every (server run, request, revision, step) started
  /// more than once.
  std::vector<std::string> repeated_executions() const;

 private:
  std::vector<std::string> dds_args() const;
  bool spawn(const std::string& label, std::vector<std::string> argv);
  RobotFleetOptions options_;
  std::filesystem::path dir_;
  std::string dds_config_;  // "" or a file:// URI
  std::string scenario_, server_yaml_;
  double agents_visible_after_ = 0;
  std::optional<dds::Participant> participant_;
  std::optional<dds::Reader<msg::AgentStatus>> agent_reader_;
  std::map<std::pair<std::string, msg::Role>, bool> agents_;
  std::map<std::string, test::ChildProcess> procs_;  // by label
  std::unique_ptr<client::Client> client_;
};

}  // namespace kvp::test
