#pragma once
// A whole deployment in real processes for reliability tests and benchmarks: kvp-server,
// kvp-sim and one kvp-agent per role, on one DDS domain, optionally all (the test's own client
// included) on a lossy copy of the loopback configuration (Cyclone's Internal/Test/
// XmitLossiness). Every process can be killed and started again; every agent appends each step
// it starts to an execution log, the evidence that no step ran twice.
//
// Files live in a fresh folder under the system's temp dir, removed by the destructor.
// Thread safety: none; one test thread drives it.

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "client/client.h"
#include "idl/dds/typed.h"
#include "process.h"

namespace kvp::test {

struct FleetOptions {
  uint32_t domain = 0;
  std::string scenario;            ///< deploy/scenarios/<scenario>.yaml
  std::string robot;               ///< the robot the agents serve
  std::vector<std::string> roles;  ///< kvp-agent --role for each agent
  double speed = 200;              ///< simulated seconds per second
  int loss_permille = 0;           ///< XmitLossiness for every process, 0..1000
  /// Appended to deploy/server.yaml (e.g. "supervision: {robot_wait: 30}").
  std::string server_yaml_extra;
  std::vector<std::string> server_args;  ///< extra kvp-server arguments
  /// Each server (by index) journals to its own file in the fleet's folder (journal(i)).
  bool journal = false;
  std::vector<std::string> agent_args;  ///< extra kvp-agent arguments
};

/// One step an agent started, from its execution log.
struct Execution {
  std::string agent;  ///< the role
  std::string agent_incarnation, incarnation;
  uint64_t command_id = 0;
  std::string request_id;
  uint32_t revision = 0, step_id = 0;
  std::string action;
  std::vector<std::string> arguments;
};

class Fleet {
 public:
  explicit Fleet(FleetOptions options);
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  const FleetOptions& options() const { return options_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// The DDS configuration every process uses ("" when lossless: the embedded default).
  const std::string& dds_config() const { return dds_config_; }

  /// Starts server `index` (several may run: one active, the others standbys); waits for "up".
  /// `extra`: arguments for this server only.
  bool start_server(size_t index = 0, const std::vector<std::string>& extra = {});
  void kill_server(int signal = 9, size_t index = 0);
  std::filesystem::path journal(size_t index) const;
  bool start_sim();  ///< waits until the test's reader sees the simulator's truth
  void kill_sim(int signal = 15);
  bool start_agent(const std::string& role);
  void kill_agent(const std::string& role, int signal = 9);
  /// Starts everything; true once the server is up and the client has discovered it.
  bool start_all(std::chrono::seconds discovery = std::chrono::seconds(60));

  client::Client& client() { return *client_; }
  test::ChildProcess* server(size_t index = 0);
  test::ChildProcess* agent(const std::string& role);

  /// A plan-and-execute request for the fleet's robot with a problem file from deploy/.
  msg::PlanRequest request(const std::string& id, const std::string& domain,
                           const std::string& problem_file) const;
  /// Sends `r` and waits for its outcome (`total` at most).
  client::Result<client::Outcome> run(msg::PlanRequest r, std::chrono::seconds total,
                                      client::Callbacks cb = {});

  /// Every step the agents started, from their execution logs (all runs of each agent).
  std::vector<Execution> executions() const;
  /// Steps started more than once, by (server run, request, revision, step):
  /// "server run X request r r2:3 action(args) x2". A server run with no memory of an earlier
  /// one (no journal) may run a request of the same name again: that is another request.
  std::vector<std::string> repeated_executions() const;
  /// Steps started more than once by any server runs together, by (request, revision, step):
  /// what a standby that takes over (or a server resuming from its journal) must never cause.
  std::vector<std::string> repeated_across_runs() const;
  /// The server runs (incarnations) whose commands the agents executed, in order of first use.
  std::vector<std::string> issuing_runs() const;
  /// The simulator's latest ground truth seen by the test.
  std::optional<msg::WorldState> truth(std::chrono::milliseconds wait);

 private:
  std::vector<std::string> dds_args() const;
  FleetOptions options_;
  std::filesystem::path dir_;
  std::string dds_config_;
  std::string server_yaml_;
  std::optional<dds::Participant> participant_;
  std::optional<dds::Reader<msg::WorldState>> worlds_;
  std::optional<msg::WorldState> truth_;
  std::map<size_t, test::ChildProcess> servers_;
  std::optional<test::ChildProcess> sim_;
  std::map<std::string, test::ChildProcess> agents_;
  std::unique_ptr<client::Client> client_;
};

/// The loopback configuration with `permille` of sent packets dropped.
std::string lossy_loopback_xml(int permille);

}  // namespace kvp::test
