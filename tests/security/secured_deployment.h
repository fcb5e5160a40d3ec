#pragma once
// Test helpers for DDS Security deployments (tests/security, tests/e2e): a deployment made by
// deploy/security/make-deployment.sh into a fresh temporary folder, and a secured deployment of
// one scenario with one identity per process. The including target defines KVP_DEPLOY_DIR,
// KVP_SERVER_BIN, KVP_SIM_BIN and KVP_AGENT_BIN and links kvp_client and kvp_test_support.

#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "client/client.h"
#include "command.h"
#include "process.h"

namespace kvp::test::security {

inline const std::string kDeploy = KVP_DEPLOY_DIR;

inline std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A deployment (CA, identities, configurations) in a fresh temporary folder, removed at exit.
struct Credentials {
  std::string dir;
  std::string make_output;
  bool ok = false;

  /// Runs the script with `args` (identities) into a new temporary folder.
  static Credentials make(const std::string& args) {
    Credentials c;
    std::string tmpl = (std::filesystem::temp_directory_path() / "kvp-sec-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) return c;
    c.dir = tmpl;
    auto run = test::run_command(kDeploy + "/security/make-deployment.sh " + c.dir + " " + args);
    c.make_output = run.out;
    c.ok = run.status == 0 && std::filesystem::exists(c.dir + "/server.xml");
    return c;
  }
  std::string config(const std::string& identity) const { return dir + "/" + identity + ".xml"; }
  std::string subject(const std::string& identity) const {
    std::istringstream lines(read(dir + "/identities.txt"));
    std::string line;
    while (std::getline(lines, line)) {
      std::istringstream f(line);
      std::string prefix, name, role, subject;
      f >> prefix >> name >> role;
      std::getline(f >> std::ws, subject);
      if (name == identity) return subject;
    }
    return "";
  }
  void remove() const {
    if (!dir.empty()) std::filesystem::remove_all(dir);
  }
};

/// Starts `argv` with its stderr into the captured stdout (through sh): the binaries log there
/// through spdlog, and Cyclone's security plugins log refused handshakes there.
inline std::optional<test::ChildProcess> spawn_logged(std::vector<std::string> argv) {
  argv.insert(argv.begin(), {"/bin/sh", "-c", "exec \"$0\" \"$@\" 2>&1"});
  return test::ChildProcess::spawn(argv);
}

// A secured deployment of one scenario: server, simulator and the robot's agents, each with its
// own identity (agent-<robot>-<role>), and client "alice" in this process.
struct SecuredDeployment {
  uint32_t domain;
  const Credentials& creds;
  std::optional<test::ChildProcess> server, sim;
  std::map<std::string, test::ChildProcess> agents;
  std::unique_ptr<client::Client> alice;
  size_t roles = 0;

  SecuredDeployment(uint32_t domain_id, const Credentials& c,
                    const std::string& scenario_name = "force_sensing",
                    const std::string& robot = "lwr1",
                    const std::vector<std::string>& robot_roles = {"arm", "force"},
                    const std::string& speed = "200")
      : domain(domain_id), creds(c), roles(robot_roles.size()) {
    const std::string d = std::to_string(domain);
    const std::string scenario = kDeploy + "/scenarios/" + scenario_name + ".yaml";
    // The server binds requests to their writers' identities (server/shell/request_origin.h).
    setenv("KVP_SECURITY_IDENTITIES", (creds.dir + "/identities.txt").c_str(), 1);
    if (auto p = spawn_logged({KVP_SERVER_BIN, "--config", kDeploy + "/server.yaml", "--domain-id",
                               d, "--dds-config", creds.config("server")})) {
      server.emplace(std::move(*p));
    }
    unsetenv("KVP_SECURITY_IDENTITIES");
    if (auto p =
            spawn_logged({KVP_SIM_BIN, "--domain-id", d, "--scenario", scenario, "--speed", speed,
                          "--log-level", "warn", "--dds-config", creds.config("simulator")})) {
      sim.emplace(std::move(*p));
    }
    for (const auto& role : robot_roles) {
      if (auto p = spawn_logged({KVP_AGENT_BIN, "--domain-id", d, "--scenario", scenario, "--robot",
                                 robot, "--role", role, "--speed", speed, "--log-level", "info",
                                 "--dds-config", creds.config("agent-" + robot + "-" + role)})) {
        agents.emplace(role, std::move(*p));
      }
    }
    auto made = client::Client::create({.domain_id = domain,
                                        .dds_config = "file://" + creds.config("client-alice"),
                                        .client_id = "alice"});
    if (made) alice = std::move(*made);
  }

  bool ready() {
    return server && sim && agents.size() == roles && alice &&
           server->wait_for_line("up", std::chrono::seconds(20)) &&
           alice->wait_for_server(std::chrono::seconds(30));
  }

  msg::PlanRequest request(const std::string& id, const std::string& domain_name = "force_sensing",
                           const std::string& problem = "force-03.kvp",
                           const std::string& robot = "lwr1") const {
    msg::PlanRequest r;
    r.request_id = id;
    r.client_id = "alice";
    r.domain = domain_name;
    r.problem = read(kDeploy + "/domains/problems/" + problem);
    r.robot_ids = {robot};
    r.options.mode = msg::Mode::kPlanAndExecute;
    return r;
  }

  client::Result<client::Outcome> run(const std::string& id) { return run(request(id)); }
  client::Result<client::Outcome> run(msg::PlanRequest r) {
    client::Timeouts t;
    t.answer = std::chrono::seconds(30);
    t.total = std::chrono::seconds(120);
    auto handle = alice->request(std::move(r), {}, t);
    if (!handle) return std::unexpected(handle.error());
    return handle->result().get();
  }

  /// Everything the simulator and the agents printed.
  std::string sim_and_agent_output() const {
    std::string out = sim ? sim->output() : "";
    for (const auto& [role, p] : agents) out += p.output();
    return out;
  }

  std::string agent_output() const {
    std::string out;
    for (const auto& [role, p] : agents) out += p.output();
    return out;
  }
};

}  // namespace kvp::test::security
