// DDS Security end to end (issue 13): a deployment made by deploy/security/make-deployment.sh
// into a temporary folder, real kvp-server, kvp-sim and kvp-agent processes each with its own
// identity, the test process as client "alice", and outsiders (kvp_security_intruder) that try
// everything an intruder could do while alice's FORCE SENSING request runs. Each test has its
// own DDS domain id (140..145, 149, 150; tests/e2e/secured_test.cc uses 146 and 147), loopback
// only.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "force_sensing_expect.h"
#include "secured_deployment.h"

using namespace kvp;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using test::security::Credentials;
using test::security::kDeploy;
using test::security::read;
using test::security::SecuredDeployment;

bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

// Simulated seconds per second for the attacked runs: slow enough that alice's request runs
// for seconds (about 3 s), all of it under attack (kAttackSeconds of attacks, 3 s of them
// before the request).
const std::string kSpeed = "20";
constexpr int kAttackSeconds = 20;

Credentials* g_main = nullptr;   // the deployment under attack
Credentials* g_other = nullptr;  // another run of make-deployment.sh: another CA

class SecurityEnv : public ::testing::Environment {
 public:
  void SetUp() override {
    const std::string ids = "--client alice --client bob --agent lwr1:arm --agent lwr1:force";
    g_main = new Credentials(Credentials::make(ids));
    g_other = new Credentials(Credentials::make(ids));
  }
  void TearDown() override {
    g_main->remove();
    g_other->remove();
  }
};
[[maybe_unused]] const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new SecurityEnv);

// What an intruder run reports (intruder.cc).
struct IntruderReport {
  std::string text;
  bool finished = false;
  int matched(const std::string& topic) const { return number("matched rt/kvp/" + topic + " "); }
  int read_count(const std::string& topic) const { return number("read rt/kvp/" + topic + " "); }
  std::string created(const std::string& topic, const std::string& kind) const {
    const std::string key = "create rt/kvp/" + topic + " " + kind + ": ";
    const auto at = text.find(key);
    if (at == std::string::npos) return "(not tried)";
    return text.substr(at + key.size(), text.find('\n', at) - at - key.size());
  }

 private:
  int number(const std::string& key) const {
    const auto at = text.find(key);
    if (at == std::string::npos) return -1;
    return std::atoi(text.c_str() + at + key.size());
  }
};

std::optional<test::ChildProcess> start_intruder(uint32_t domain, const std::string& config,
                                                 const std::string& victim, double seconds) {
  std::random_device seed;
  return test::security::spawn_logged({KVP_INTRUDER_BIN, std::to_string(domain), config, victim,
                                       "lwr1", std::to_string(seconds), std::to_string(seed())});
}

IntruderReport finish(std::optional<test::ChildProcess>& intruder) {
  IntruderReport r;
  if (!intruder) return r;
  r.finished = intruder->wait_for_line("intruder done", 60s);
  r.text = intruder->output();
  return r;
}

// Agents executed only the server's commands: none of the intruder's (ids 9000000+) and no
// STOP (a successful run stops nothing).
void expect_agents_untouched(const SecuredDeployment& d) {
  const std::string out = d.agent_output();
  EXPECT_FALSE(contains(out, "command 9000")) << out;
  EXPECT_FALSE(contains(out, "stop requested")) << out;
  EXPECT_TRUE(contains(out, "accepted")) << "the agents ran none of the server's steps:\n" << out;
}

// An outsider that is not part of the deployment: nothing it writes reaches anyone, it reads
// nothing, and the server never hears of it.
// `check_logs(deployment's logs, reports)`: what must have been logged about the outsiders.
// `configs`: one intruder process per configuration, all at once (another deployment's
// identities each have only their role's permissions, so together they try everything).
using LogCheck = std::function<void(const std::string&, const std::vector<IntruderReport>&)>;
void run_outsider(uint32_t domain, const std::vector<std::string>& configs,
                  const LogCheck& check_logs) {
  ASSERT_TRUE(g_main->ok) << g_main->make_output;
  SecuredDeployment d(domain, *g_main, "force_sensing", "lwr1", {"arm", "force"}, kSpeed);
  ASSERT_TRUE(d.ready());
  const std::string victim = "alice/victim";
  std::vector<std::optional<test::ChildProcess>> intruders;
  for (const auto& config : configs) {
    intruders.push_back(start_intruder(domain, config, victim, kAttackSeconds));
    ASSERT_TRUE(intruders.back());
  }
  // The attacks overlap the victim's whole run: they are under way (and have had the time a
  // valid identity needs to be discovered) before it starts, and last longer than it does.
  for (auto& intruder : intruders) ASSERT_TRUE(intruder->wait_for_line("intruder attacking", 20s));
  std::this_thread::sleep_for(3s);
  const auto started = std::chrono::steady_clock::now();
  auto outcome = d.run(victim);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(kAttackSeconds - 3))
      << "the victim's run outlasted the attacks";
  std::vector<IntruderReport> reports;
  for (auto& intruder : intruders) reports.push_back(finish(intruder));
  test::expect_truthful_force_sensing(outcome);
  for (const auto& report : reports) {
    ASSERT_TRUE(report.finished) << report.text;
    for (const auto* topic :
         {"plan_request", "cancel", "step_command", "step_result", "world_state"}) {
      EXPECT_EQ(report.matched(topic), 0) << topic << "\n" << report.text;
    }
    EXPECT_EQ(report.read_count("plan"), 0) << report.text;
    EXPECT_EQ(report.read_count("execution_status"), 0) << report.text;
  }
  // Every attempt was made: some intruder had a writer for each topic.
  for (const auto* topic :
       {"plan_request", "cancel", "step_command", "step_result", "world_state"}) {
    EXPECT_TRUE(std::any_of(reports.begin(), reports.end(), [&](const IntruderReport& r) {
      return r.created(topic, "writer") == "ok";
    })) << topic;
  }
  const std::string server_log = d.server->output();
  EXPECT_FALSE(contains(server_log, "intruder/")) << server_log;
  EXPECT_FALSE(contains(server_log, "cancel of request")) << server_log;
  EXPECT_TRUE(contains(server_log, "request alice/victim (client id alice) from \"" +
                                       g_main->subject("client-alice") + "\""))
      << server_log;
  check_logs(server_log + d.sim_and_agent_output(), reports);
  expect_agents_untouched(d);
}

}  // namespace

TEST(Security, DeploymentHasAnIdentityAndConfigurationPerProcess) {
  ASSERT_TRUE(g_main->ok) << g_main->make_output;
  for (const auto* id : {"server", "simulator", "scene", "monitor", "agent-lwr1-arm",
                         "agent-lwr1-force", "client-alice", "client-bob"}) {
    const std::string xml = read(g_main->config(id));
    EXPECT_TRUE(contains(xml, "<NetworkInterface name=\"lo\"/>")) << id;
    EXPECT_TRUE(contains(xml, "<Peer Address=\"127.0.0.1\"/>")) << id;
    EXPECT_TRUE(contains(xml, "libdds_security_auth.so")) << id;
    EXPECT_TRUE(contains(xml, "/ca/crl.pem</CRL>")) << id;
    EXPECT_TRUE(contains(xml, "/" + std::string(id) + "/permissions.p7s")) << id;
    EXPECT_FALSE(g_main->subject(id).empty()) << id;
  }
  // Every kvp topic is encrypted, and unauthenticated participants are refused.
  const std::string gov = read(g_main->dir + "/governance.xml");
  EXPECT_TRUE(contains(gov, "<allow_unauthenticated_participants>false<"));
  EXPECT_TRUE(contains(gov, "<topic_expression>*</topic_expression>"));
  EXPECT_TRUE(contains(gov, "<data_protection_kind>ENCRYPT</data_protection_kind>"));
  // Private keys are readable by their owner only.
  const auto perms = fs::status(g_main->dir + "/server/key.pem").permissions();
  EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
}

TEST(Security, ForceSensingRunsSecuredWithOneIdentityPerProcess) {
  ASSERT_TRUE(g_main->ok) << g_main->make_output;
  SecuredDeployment d(140, *g_main);
  ASSERT_TRUE(d.ready());
  test::expect_truthful_force_sensing(d.run("alice/fs"));
  const std::string server_log = d.server->output();
  EXPECT_TRUE(contains(server_log, "request alice/fs (client id alice) from \"" +
                                       g_main->subject("client-alice") + "\""))
      << server_log;
  EXPECT_TRUE(contains(server_log, "secured: ")) << server_log;
}

TEST(Security, AnOutsiderWithoutCredentialsAchievesNothing) {
  // The plain loopback configuration: no identity at all. There is no handshake to fail: the
  // secured participants ignore its unauthenticated discovery without a word (Cyclone logs
  // nothing reliably on either side), so only "nothing happened" is asserted.
  run_outsider(141, {"-"}, [](const std::string&, const std::vector<IntruderReport>&) {});
}

TEST(Security, AnOutsiderWithAnotherCasCertificateAchievesNothing) {
  ASSERT_TRUE(g_other->ok) << g_other->make_output;
  // Complete, valid identities of another deployment (another CA), even named like ours: its
  // client, its server (step commands) and its force agent (step results, world state).
  const std::vector<std::string> names = {"client-alice", "server", "agent-lwr1-force"};
  std::vector<std::string> configs;
  for (const auto& n : names) configs.push_back(g_other->config(n));
  const auto org = [](const Credentials& c) {  // "KVP deployment <tag>"
    const std::string subject = c.subject("server");
    return subject.substr(subject.find(",O=") + 3);
  };
  const std::string refused =
      "Certificate not valid: error: unable to get local issuer "
      "certificate; subject: /O=";
  run_outsider(142, configs, [&](const std::string& logs, const auto& reports) {
    // Each handshake between an outsider and a deployment process fails on the certificate:
    // whichever side answers the handshake logs the other's subject.
    for (size_t i = 0; i < names.size(); ++i) {
      const bool ours_refused = contains(logs, refused + org(*g_other) + "/CN=" + names[i]);
      const bool theirs_refused = contains(reports[i].text, refused + org(*g_main) + "/CN=");
      EXPECT_TRUE(ours_refused || theirs_refused) << names[i] << "\n" << reports[i].text;
    }
  });
}

TEST(Security, AValidClientCannotOverstepItsPermissions) {
  ASSERT_TRUE(g_main->ok) << g_main->make_output;
  SecuredDeployment d(143, *g_main, "force_sensing", "lwr1", {"arm", "force"}, kSpeed);
  ASSERT_TRUE(d.ready());
  const std::string victim = "alice/victim";
  auto intruder = start_intruder(143, g_main->config("client-bob"), victim, kAttackSeconds);
  ASSERT_TRUE(intruder);
  // Bob's writes reach the server before alice's request starts, and go on after it ends.
  ASSERT_TRUE(intruder->wait_for_line("intruder matched", 20s)) << intruder->output();
  const auto started = std::chrono::steady_clock::now();
  auto outcome = d.run(victim);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(kAttackSeconds - 3))
      << "the victim's run outlasted the attacks";
  const auto report = finish(intruder);
  // Its own permissions refuse what a client may not do, before anything is sent.
  for (const auto* topic : {"step_command", "step_result", "world_state"}) {
    EXPECT_TRUE(contains(report.created(topic, "writer"), "Not Allowed By Security"))
        << topic << "\n"
        << report.text;
  }
  // What a client may do reaches the server: its requests, and its cancel of alice's request,
  // which the server refuses (the request came from another identity) and logs.
  EXPECT_GE(report.matched("plan_request"), 1) << report.text;
  EXPECT_GE(report.matched("cancel"), 1) << report.text;
  test::expect_truthful_force_sensing(outcome);
  const std::string server_log = d.server->output();
  EXPECT_TRUE(contains(
      server_log, "cancel of request alice/victim from \"" + g_main->subject("client-bob") + "\""))
      << server_log;
  EXPECT_TRUE(contains(
      server_log, "refused: the request came from \"" + g_main->subject("client-alice") + "\""))
      << server_log;
  // Bob's requests are logged under his authenticated subject, whatever client id they claim.
  EXPECT_TRUE(std::regex_search(server_log,
                                std::regex("request intruder/[0-9]+ \\(client id e2e\\) from \"" +
                                           g_main->subject("client-bob") + "\"")))
      << server_log;
  expect_agents_untouched(d);
}

TEST(Security, TwoDeploymentsDoNotAcceptEachOthersParticipants) {
  ASSERT_TRUE(g_main->ok && g_other->ok);
  // Each deployment's own client reaches its server; the other deployment's does not.
  for (const auto& [server_side, client_side, domain] :
       {std::tuple{g_main, g_other, 144u}, std::tuple{g_other, g_main, 145u}}) {
    setenv("KVP_SECURITY_IDENTITIES", (server_side->dir + "/identities.txt").c_str(), 1);
    auto server = test::ChildProcess::spawn({KVP_SERVER_BIN, "--config", kDeploy + "/server.yaml",
                                             "--domain-id", std::to_string(domain), "--dds-config",
                                             server_side->config("server")});
    unsetenv("KVP_SECURITY_IDENTITIES");
    ASSERT_TRUE(server && server->wait_for_line("up", 20s));
    auto own = start_intruder(domain, server_side->config("client-bob"), "x", 6);
    auto foreign = start_intruder(domain, client_side->config("client-bob"), "x", 6);
    const auto own_report = finish(own);
    const auto foreign_report = finish(foreign);
    EXPECT_GE(own_report.matched("plan_request"), 1) << own_report.text;
    EXPECT_GE(own_report.read_count("execution_status"), 1) << own_report.text;
    EXPECT_EQ(foreign_report.matched("plan_request"), 0) << foreign_report.text;
    EXPECT_EQ(foreign_report.matched("cancel"), 0) << foreign_report.text;
    EXPECT_EQ(foreign_report.read_count("plan"), 0) << foreign_report.text;
    EXPECT_EQ(foreign_report.read_count("execution_status"), 0) << foreign_report.text;
  }
}

TEST(Security, ARevokedIdentityIsRefusedAndTheOthersKeepWorking) {
  // Its own deployment (revocation changes it): revoke bob with deploy/security/revoke.sh.
  const auto creds = Credentials::make("--client alice --client bob --agent lwr1:arm");
  ASSERT_TRUE(creds.ok) << creds.make_output;
  // Bob keeps the revocation list of before (an attacker's copy): his own side then still
  // starts; the deployment's side must refuse him.
  const std::string stale = creds.dir + "/client-bob-stale.xml";
  auto prep = test::run_command("cp " + creds.dir + "/ca/crl.pem " + creds.dir +
                                "/bob-old-crl.pem && sed 's|/ca/crl.pem|/bob-old-crl.pem|' " +
                                creds.config("client-bob") + " > " + stale + " && " + kDeploy +
                                "/security/revoke.sh " + creds.dir + " client-bob");
  ASSERT_EQ(prep.status, 0) << prep.out;
  EXPECT_TRUE(contains(prep.out, "revoked client-bob")) << prep.out;
  EXPECT_FALSE(contains(read(creds.dir + "/identities.txt"), "client-bob"));
  setenv("KVP_SECURITY_IDENTITIES", (creds.dir + "/identities.txt").c_str(), 1);
  auto server =
      test::security::spawn_logged({KVP_SERVER_BIN, "--config", kDeploy + "/server.yaml",
                                    "--domain-id", "149", "--dds-config", creds.config("server")});
  unsetenv("KVP_SECURITY_IDENTITIES");
  ASSERT_TRUE(server && server->wait_for_line("up", 20s));
  auto bob = start_intruder(149, stale, "x", 6);
  auto alice = start_intruder(149, creds.config("client-alice"), "x", 6);
  const auto bob_report = finish(bob);
  const auto alice_report = finish(alice);
  EXPECT_GE(alice_report.matched("plan_request"), 1) << alice_report.text;
  EXPECT_GE(alice_report.read_count("execution_status"), 1) << alice_report.text;
  EXPECT_EQ(bob_report.matched("plan_request"), 0) << bob_report.text;
  EXPECT_EQ(bob_report.matched("cancel"), 0) << bob_report.text;
  EXPECT_EQ(bob_report.read_count("plan"), 0) << bob_report.text;
  EXPECT_EQ(bob_report.read_count("execution_status"), 0) << bob_report.text;
  EXPECT_TRUE(contains(server->output(), "certificate revoked")) << server->output();
  // With the current list, the revoked identity cannot even create its participant.
  auto current = start_intruder(149, creds.config("client-bob"), "x", 1);
  const auto current_report = finish(current);
  EXPECT_TRUE(contains(current_report.text, "participant: ")) << current_report.text;
  creds.remove();
}

TEST(Security, EachRoleGetsExactlyThePermissionsOfItsRole) {
  ASSERT_TRUE(g_main->ok) << g_main->make_output;
  // identity -> the intruder's entities its own access control must allow (all others refused
  // with "Not Allowed By Security"), deploy/security/README.md "Identities and roles".
  const std::map<std::string, std::set<std::string>> allowed = {
      // A standby server follows the active one's plans and statuses.
      {"server", {"step_command writer", "plan reader", "execution_status reader"}},
      {"simulator", {"world_state writer"}},
      {"scene", {}},
      {"monitor", {"plan reader", "execution_status reader"}},
      {"agent-lwr1-force", {"step_result writer", "world_state writer"}},
      {"client-bob",
       {"plan_request writer", "cancel writer", "plan reader", "execution_status reader"}},
  };
  const std::vector<std::pair<std::string, std::string>> entities = {
      {"plan_request", "writer"},    {"cancel", "writer"},      {"step_command", "writer"},
      {"step_result", "writer"},     {"world_state", "writer"}, {"plan", "reader"},
      {"execution_status", "reader"}};
  for (const auto& [identity, ok] : allowed) {
    auto intruder = start_intruder(150, g_main->config(identity), "x", 0.2);
    const auto report = finish(intruder);
    ASSERT_TRUE(report.finished) << identity << "\n" << report.text;
    for (const auto& [topic, kind] : entities) {
      const std::string created = report.created(topic, kind);
      if (ok.contains(topic + " " + kind)) {
        EXPECT_EQ(created, "ok") << identity << ": " << topic << " " << kind;
      } else {
        EXPECT_TRUE(contains(created, "Not Allowed By Security"))
            << identity << ": " << topic << " " << kind << ": " << created;
      }
    }
  }
}
