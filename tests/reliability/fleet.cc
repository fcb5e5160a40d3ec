#include "fleet.h"
#include "file_text.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "idl/dds/participant.h"
#include "idl/msg/time.h"

namespace kvp::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kDeploy = KVP_DEPLOY_DIR;

}  // namespace

std::string lossy_loopback_xml(int permille) {
  std::string xml = read_file(kDeploy + "/cyclonedds/loopback.xml");
  const std::string close = "  </Domain>";
  const auto at = xml.find(close);
  if (at == std::string::npos) return xml;
  xml.insert(at, fmt::format("    <Internal><Test><XmitLossiness>{}</XmitLossiness></Test>"
                             "</Internal>\n",
                             permille));
  return xml;
}

Fleet::Fleet(FleetOptions options) : options_(std::move(options)) {
  dir_ = fs::temp_directory_path() / fmt::format("kvp-fleet-{}-{}", getpid(), options_.domain);
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  if (options_.loss_permille > 0) {
    write_file(dir_ / "dds.xml", lossy_loopback_xml(options_.loss_permille));
    dds_config_ = "file://" + (dir_ / "dds.xml").string();
  }
  // The server's configuration: deploy/server.yaml plus the test's extra keys, in a folder
  // whose links make its relative paths (domains/, models/) resolve as in deploy/.
  for (const char* sub : {"domains", "models", "scenarios", "cyclonedds"}) {
    std::error_code ec;
    fs::create_directory_symlink(fs::path(kDeploy) / sub, dir_ / sub, ec);
  }
  server_yaml_ = (dir_ / "server.yaml").string();
  write_file(server_yaml_,
             read_file(kDeploy + "/server.yaml") + "\n" + options_.server_yaml_extra + "\n");
  auto p = dds::Participant::create({.domain_id = options_.domain, .config = dds_config_});
  if (p) {
    participant_.emplace(std::move(*p));
    if (auto r = dds::Reader<msg::WorldState>::create(*participant_))
      worlds_.emplace(std::move(*r));
  }
  auto c = client::Client::create(
      {.domain_id = options_.domain, .dds_config = dds_config_, .client_id = "fleet"});
  if (c) client_ = std::move(*c);
}

Fleet::~Fleet() {
  client_.reset();
  agents_.clear();
  sim_.reset();
  servers_.clear();
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::vector<std::string> Fleet::dds_args() const {
  std::vector<std::string> a = {"--domain-id", std::to_string(options_.domain)};
  if (!dds_config_.empty()) a.insert(a.end(), {"--dds-config", (dir_ / "dds.xml").string()});
  return a;
}

std::filesystem::path Fleet::journal(size_t index) const {
  return dir_ / fmt::format("journal-{}.jsonl", index);
}

bool Fleet::start_server(size_t index, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {KVP_SERVER_BIN, "--config", server_yaml_};
  for (auto& a : dds_args()) argv.push_back(a);
  for (auto& a : options_.server_args) argv.push_back(a);
  if (options_.journal) argv.insert(argv.end(), {"--journal", journal(index).string()});
  for (auto& a : extra) argv.push_back(a);
  servers_.erase(index);
  if (auto p = ChildProcess::spawn(argv)) servers_.emplace(index, std::move(*p));
  auto* s = server(index);
  return s && s->wait_for_line("up", 30s);
}

void Fleet::kill_server(int signal, size_t index) {
  auto* s = server(index);
  if (!s) return;
  s->kill(signal);
  (void)s->wait(10s);
  servers_.erase(index);
}

ChildProcess* Fleet::server(size_t index) {
  auto it = servers_.find(index);
  return it == servers_.end() ? nullptr : &it->second;
}

bool Fleet::start_sim() {
  const double started = msg::to_seconds(msg::now());
  std::vector<std::string> argv = {KVP_SIM_BIN,
                                   "--scenario",
                                   kDeploy + "/scenarios/" + options_.scenario + ".yaml",
                                   "--speed",
                                   std::to_string(options_.speed),
                                   "--log-level",
                                   "warn"};
  for (auto& a : dds_args()) argv.push_back(a);
  sim_.reset();
  truth_.reset();
  if (auto p = ChildProcess::spawn(argv)) sim_.emplace(std::move(*p));
  if (!sim_) return false;
  for (int i = 0; i < 1200; ++i) {  // 60 s: discovery under 40 % loss on a loaded box
    auto t = truth(0ms);
    if (t && msg::to_seconds(t->stamp) >= started - 0.01) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

void Fleet::kill_sim(int signal) {
  if (!sim_) return;
  sim_->kill(signal);
  (void)sim_->wait(10s);
  sim_.reset();
}

bool Fleet::start_agent(const std::string& role) {
  std::vector<std::string> argv = {KVP_AGENT_BIN,
                                   "--scenario",
                                   kDeploy + "/scenarios/" + options_.scenario + ".yaml",
                                   "--robot",
                                   options_.robot,
                                   "--role",
                                   role,
                                   "--speed",
                                   std::to_string(options_.speed),
                                   "--log-level",
                                   "warn",
                                   "--execution-log",
                                   (dir_ / ("exec-" + role + ".jsonl")).string()};
  for (auto& a : dds_args()) argv.push_back(a);
  for (auto& a : options_.agent_args) argv.push_back(a);
  agents_.erase(role);
  auto p = ChildProcess::spawn(argv);
  if (!p) return false;
  auto [it, ok] = agents_.emplace(role, std::move(*p));
  return it->second.wait_for_line("ready", 30s);
}

void Fleet::kill_agent(const std::string& role, int signal) {
  auto it = agents_.find(role);
  if (it == agents_.end()) return;
  it->second.kill(signal);
  (void)it->second.wait(10s);
  agents_.erase(it);
}

ChildProcess* Fleet::agent(const std::string& role) {
  auto it = agents_.find(role);
  return it == agents_.end() ? nullptr : &it->second;
}

bool Fleet::start_all(std::chrono::seconds discovery) {
  if (!client_ || !worlds_) return false;
  if (!start_server()) return false;
  for (const auto& role : options_.roles) {
    if (!start_agent(role)) return false;
  }
  if (!start_sim()) return false;
  return client_->wait_for_server(discovery);
}

msg::PlanRequest Fleet::request(const std::string& id, const std::string& domain,
                                const std::string& problem_file) const {
  msg::PlanRequest r;
  r.request_id = id;
  r.domain = domain;
  r.problem = read_file(kDeploy + "/domains/problems/" + problem_file);
  r.robot_ids = {options_.robot};
  r.options.mode = msg::Mode::kPlanAndExecute;
  return r;
}

client::Result<client::Outcome> Fleet::run(msg::PlanRequest r, std::chrono::seconds total,
                                           client::Callbacks cb) {
  client::Timeouts t;
  t.answer = total;
  t.total = total;
  auto handle = client_->request(std::move(r), std::move(cb), t);
  if (!handle) return std::unexpected(handle.error());
  return handle->result().get();
}

std::vector<Execution> Fleet::executions() const {
  std::vector<Execution> out;
  for (const auto& role : options_.roles) {
    std::ifstream in(dir_ / ("exec-" + role + ".jsonl"));
    std::string line;
    while (std::getline(in, line)) {
      try {
        const auto j = nlohmann::json::parse(line);
        Execution e;
        e.agent = role;
        e.agent_incarnation = j.at("agent_incarnation").get<std::string>();
        e.incarnation = j.at("incarnation").get<std::string>();
        e.command_id = j.at("command_id").get<uint64_t>();
        e.request_id = j.at("request_id").get<std::string>();
        e.revision = j.at("revision").get<uint32_t>();
        e.step_id = j.at("step_id").get<uint32_t>();
        e.action = j.at("action").get<std::string>();
        e.arguments = j.at("arguments").get<std::vector<std::string>>();
        out.push_back(std::move(e));
      } catch (const std::exception&) {
        // A line torn by a kill: not an execution that completed its log entry.
      }
    }
  }
  return out;
}

std::vector<std::string> Fleet::repeated_executions() const {
  std::map<std::tuple<std::string, std::string, uint32_t, uint32_t>, std::vector<const Execution*>>
      by_step;
  const auto all = executions();
  for (const auto& e : all) {
    by_step[{e.incarnation, e.request_id, e.revision, e.step_id}].push_back(&e);
  }
  std::vector<std::string> out;
  for (const auto& [key, list] : by_step) {
    if (list.size() < 2) continue;
    const auto& e = *list.front();
    std::string args;
    for (const auto& a : e.arguments) args += (args.empty() ? "" : ", ") + a;
    out.push_back(fmt::format("server run {} request {} r{}:{} {}({}) x{}", e.incarnation,
                              e.request_id, e.revision, e.step_id, e.action, args, list.size()));
  }
  return out;
}

std::vector<std::string> Fleet::repeated_across_runs() const {
  std::map<std::tuple<std::string, uint32_t, uint32_t>, std::vector<const Execution*>> by_step;
  const auto all = executions();
  for (const auto& e : all) by_step[{e.request_id, e.revision, e.step_id}].push_back(&e);
  std::vector<std::string> out;
  for (const auto& [key, list] : by_step) {
    if (list.size() < 2) continue;
    const auto& e = *list.front();
    std::string runs;
    for (const auto* x : list) runs += (runs.empty() ? "" : ", ") + x->incarnation;
    out.push_back(fmt::format("request {} r{}:{} {} x{} (server runs {})", e.request_id, e.revision,
                              e.step_id, e.action, list.size(), runs));
  }
  return out;
}

std::vector<std::string> Fleet::issuing_runs() const {
  std::vector<std::string> out;
  for (const auto& e : executions()) {
    if (std::find(out.begin(), out.end(), e.incarnation) == out.end()) out.push_back(e.incarnation);
  }
  return out;
}

std::optional<msg::WorldState> Fleet::truth(std::chrono::milliseconds wait) {
  const auto until = std::chrono::steady_clock::now() + wait;
  do {
    if (auto got = worlds_->take()) {
      for (auto& s : *got) {
        if (!s.info.valid_data) {
          if (s.data.source_id == "simulator/truth") truth_.reset();
          continue;
        }
        if (s.data.source_id == "simulator/truth") truth_ = std::move(s.data);
      }
    }
    if (truth_ || wait.count() == 0) break;
    std::this_thread::sleep_for(20ms);
  } while (std::chrono::steady_clock::now() < until);
  return truth_;
}

}  // namespace kvp::test
