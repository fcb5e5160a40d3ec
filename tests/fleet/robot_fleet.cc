#include "robot_fleet.h"
#include "file_text.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "idl/dds/participant.h"
#include "idl/msg/topics.h"

namespace kvp::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kDeploy = KVP_DEPLOY_DIR;

// FORCE SENSING with `robots` LWRs on a line and `containers` containers on `source` (within
// 0.1 m of its pose, inside the server's world_facts `within` of 0.15 m), every other one
// spillable, so plans of both branches run. Actions as deploy/scenarios/force_sensing.yaml.
std::string scenario_yaml(int robots, int containers, bool nearest_last) {
  std::string y = "name: force_sensing_fleet\nlocations:\n";
  y += "  - {name: source, pose: [0.6, -0.4, 0.80]}\n  - {name: target, pose: [0.6, 0.4, 0.80]}\n";
  y += "objects:\n";
  for (int c = 1; c <= containers; ++c) {
    const double a = 0.618 * c * 6.2831853;  // spread on a disc of radius 0.1 m
    const double rad = 0.1 * std::sqrt(static_cast<double>(c) / containers);
    y += fmt::format(
        "  - {{id: c{}, type: container, shape: \"cylinder 0.04 0.12\", pose: [{:.4f}, {:.4f}, "
        "0.80], hidden: {{spillable: \"{}\", weight: \"{}\"}}}}\n",
        c, 0.6 + rad * std::cos(a), -0.4 + rad * std::sin(a), c % 2 ? "true" : "false",
        c % 2 ? "0.35" : "0.05");
  }
  y += "robots:\n";
  for (int r = 1; r <= robots; ++r) {
    const int place = nearest_last ? robots - r : r - 1;
    y += fmt::format("  - {{id: {}, base_pose: [{:.1f}, {:.1f}, 0.0]}}\n",
                     RobotFleet::robot_name(r), -2.0 * (place / 10), 0.5 * (place % 10));
  }
  y += R"(actions:
  grasp:           {role: arm, effect: pick, object_arg: 0, duration: 2.0}
  lift:            {role: force_sensor, effect: lift, object_arg: 0, attribute: spillable,
                    height: 0.10, duration: 1.5}
  transferFast:    {role: arm, effect: transfer, object_arg: 0, location_arg: 2, height: 0.10,
                    duration: 2.0}
  transferUpright: {role: arm, effect: transfer, object_arg: 0, location_arg: 2, height: 0.10,
                    duration: 5.0}
  putDown:         {role: arm, effect: place, object_arg: 0, location_arg: 1, duration: 1.5}
  senseWeight:     {role: force_sensor, effect: sense_value, object_arg: 0, attribute: weight,
                    duration: 0.5}
faults: []
)";
  return y;
}

std::string config_with_index(int max_index) {
  std::string xml = read_file(kDeploy + "/cyclonedds/loopback.xml");
  const std::string open = "<MaxAutoParticipantIndex>";
  const auto a = xml.find(open);
  const auto b = xml.find("</MaxAutoParticipantIndex>");
  if (a == std::string::npos || b == std::string::npos) return xml;
  return xml.substr(0, a + open.size()) + std::to_string(max_index) + xml.substr(b);
}

}  // namespace

std::optional<long> rss_kib(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/status", pid));
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with("VmRSS:")) return std::stol(line.substr(6));
  }
  return std::nullopt;
}

std::string RobotFleet::robot_name(int i) { return fmt::format("r{:02d}", i); }

RobotFleet::RobotFleet(RobotFleetOptions options) : options_(std::move(options)) {
  dir_ = fs::temp_directory_path() / fmt::format("kvp-robots-{}-{}", getpid(), options_.domain);
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  if (options_.max_participant_index > 0) {
    write_file(dir_ / "dds.xml", config_with_index(options_.max_participant_index));
    dds_config_ = "file://" + (dir_ / "dds.xml").string();
  }
  scenario_ = (dir_ / "scenario.yaml").string();
  write_file(scenario_, scenario_yaml(options_.robots, options_.containers, options_.nearest_last));
  // deploy/server.yaml (relative paths resolved through links, as in tests/reliability) with
  // supervision for a loaded machine: 50 processes share two cores.
  for (const char* sub : {"domains", "models", "scenarios", "cyclonedds"}) {
    std::error_code ec;
    fs::create_directory_symlink(fs::path(kDeploy) / sub, dir_ / sub, ec);
  }
  server_yaml_ = (dir_ / "server.yaml").string();
  write_file(server_yaml_, read_file(kDeploy + "/server.yaml") +
                               fmt::format("\nsupervision: {{robot_wait: 60, agent_stale_after: "
                                           "{}, lost_agent_wait: {}}}\n",
                                           options_.agent_lease + 1, options_.lost_agent_wait));
  auto p = dds::Participant::create({.domain_id = options_.domain, .config = dds_config_});
  if (p) {
    participant_.emplace(std::move(*p));
    // Requesting no liveliness lease (as the server does) matches agents offering any lease.
    auto qos = msg::Topic<msg::AgentStatus>::qos();
    qos.liveliness_lease = 0;
    if (auto r = dds::Reader<msg::AgentStatus>::create(*participant_, qos)) {
      agent_reader_.emplace(std::move(*r));
    }
  }
  auto c = client::Client::create(
      {.domain_id = options_.domain, .dds_config = dds_config_, .client_id = "fleet"});
  if (c) client_ = std::move(*c);
}

RobotFleet::~RobotFleet() {
  client_.reset();
  procs_.clear();  // SIGKILL and reap
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::vector<std::string> RobotFleet::dds_args() const {
  std::vector<std::string> a = {"--domain-id", std::to_string(options_.domain)};
  if (!dds_config_.empty()) a.insert(a.end(), {"--dds-config", (dir_ / "dds.xml").string()});
  return a;
}

bool RobotFleet::spawn(const std::string& label, std::vector<std::string> argv) {
  for (auto& a : dds_args()) argv.push_back(a);
  procs_.erase(label);
  auto p = ChildProcess::spawn(argv);
  if (!p) return false;
  procs_.emplace(label, std::move(*p));
  return true;
}

std::set<std::pair<std::string, msg::Role>> RobotFleet::visible_agents() {
  if (agent_reader_) {
    while (true) {
      auto samples = agent_reader_->take(256);
      if (!samples || samples->empty()) break;
      for (const auto& s : *samples) {
        const bool alive = s.info.valid_data && s.data.state != msg::AgentState::kShutdown &&
                           s.info.instance_state == DDS_IST_ALIVE;
        agents_[{s.data.robot_id, s.data.role}] = alive;
      }
    }
  }
  std::set<std::pair<std::string, msg::Role>> out;
  for (const auto& [key, alive] : agents_) {
    if (alive) out.insert(key);
  }
  return out;
}

bool RobotFleet::start(std::chrono::seconds discovery) {
  if (!client_ || !agent_reader_) return false;
  for (int i = 1; i <= options_.servers; ++i) {
    if (!spawn(fmt::format("server{}", i), {KVP_SERVER_BIN, "--config", server_yaml_})) {
      return false;
    }
  }
  if (!spawn("sim", {KVP_SIM_BIN, "--scenario", scenario_, "--speed",
                     std::to_string(options_.speed), "--log-level", "warn"})) {
    return false;
  }
  const auto t0 = Clock::now();
  for (int r = 1; r <= options_.robots; ++r) {
    const std::string robot = robot_name(r);
    if (!spawn("agent " + robot,
               {KVP_AGENT_BIN, "--scenario", scenario_, "--robot", robot, "--role", "arm,force",
                "--speed", std::to_string(options_.speed), "--log-level", "warn",
                "--liveliness-lease", std::to_string(options_.agent_lease), "--execution-log",
                (dir_ / fmt::format("exec-{}.jsonl", robot)).string()})) {
      return false;
    }
  }
  const auto deadline = t0 + discovery;
  const size_t want = static_cast<size_t>(options_.robots) * 2;
  while (visible_agents().size() < want) {
    if (Clock::now() > deadline) {
      std::fprintf(stderr, "fleet: %zu of %zu agents visible after %lld s\n",
                   visible_agents().size(), want, static_cast<long long>(discovery.count()));
      return false;
    }
    std::this_thread::sleep_for(50ms);
  }
  agents_visible_after_ = std::chrono::duration<double>(Clock::now() - t0).count();
  for (int i = 1; i <= options_.servers; ++i) {
    if (!procs_.at(fmt::format("server{}", i)).wait_for_line("up", 60s)) {
      std::fprintf(stderr, "fleet: server %d not up\n", i);
      return false;
    }
  }
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  if (!client_->wait_for_server(std::max(left, std::chrono::milliseconds(1000)))) {
    std::fprintf(stderr, "fleet: the client did not discover the server\n");
    return false;
  }
  return true;
}

bool RobotFleet::start_monitor(const std::string& request_id) {
  if (!spawn("monitor", {KVP_CLI_BIN, "monitor", request_id, "--color", "never"})) return false;
  return procs_.at("monitor").wait_for_line(request_id, 60s);
}

msg::PlanRequest RobotFleet::request(const std::string& id, int container, bool back) const {
  msg::PlanRequest r;
  r.request_id = id;
  r.domain = "force_sensing";
  r.problem = fmt::format(
      "problem move_c{0} for force_sensing\n\nobjects:\n  c{0} : container\n  source target : "
      "table\n\ninit:\n  K(handEmpty)\n  K(on(c{0}, {1}))\n\ngoal:\n  K(on(c{0}, {2})) "
      "&\n  K(handEmpty)\n",
      container, back ? "target" : "source", back ? "source" : "target");
  r.options.mode = msg::Mode::kPlanAndExecute;
  return r;  // robot_ids empty: the dispatcher chooses
}

std::vector<std::pair<std::string, pid_t>> RobotFleet::processes() const {
  std::vector<std::pair<std::string, pid_t>> out;
  for (const auto& [label, p] : procs_) out.emplace_back(label, p.pid());
  return out;
}

test::ChildProcess* RobotFleet::server(int i) {
  auto it = procs_.find(fmt::format("server{}", i + 1));
  return it == procs_.end() ? nullptr : &it->second;
}

void RobotFleet::kill_server(int i, int signal) {
  auto* s = server(i);
  if (s == nullptr) return;
  s->kill(signal);
  (void)s->wait(10s);
}

std::vector<StartedStep> RobotFleet::started_steps() const {
  std::vector<StartedStep> out;
  for (int r = 1; r <= options_.robots; ++r) {
    std::ifstream in(dir_ / fmt::format("exec-{}.jsonl", robot_name(r)));
    std::string line;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded()) continue;
      out.push_back({.robot = j.value("robot", ""),
                     .role = j.value("role", ""),
                     .incarnation = j.value("incarnation", ""),
                     .request_id = j.value("request_id", ""),
                     .command_id = j.value("command_id", uint64_t{0}),
                     .revision = j.value("revision", 0u),
                     .step_id = j.value("step_id", 0u),
                     .action = j.value("action", "")});
    }
  }
  return out;
}

std::vector<std::string> RobotFleet::repeated_executions() const {
  std::map<std::tuple<std::string, std::string, uint32_t, uint32_t>, std::pair<int, std::string>>
      seen;
  for (const auto& s : started_steps()) {
    auto& e = seen[{s.incarnation, s.request_id, s.revision, s.step_id}];
    e.first += 1;
    e.second = s.action;
  }
  std::vector<std::string> out;
  for (const auto& [key, e] : seen) {
    if (e.first > 1) {
      out.push_back(fmt::format("server run {} request {} rev {} step {} {} x{}", std::get<0>(key),
                                std::get<1>(key), std::get<2>(key), std::get<3>(key), e.second,
                                e.first));
    }
  }
  return out;
}

}  // namespace kvp::test
