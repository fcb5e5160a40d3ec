// kvp-web's monitor beside real kvp-server processes (domain 44): with a standby running, the
// active server SIGKILLed mid-step of FORCE SENSING; the monitor follows the server that took
// over (its active server, the statuses it writes) and ends with the request SUCCEEDED and
// every executed step done, as the client saw it.
#include <gtest/gtest.h>
#include <signal.h>

#include <regex>
#include <thread>

#include "client/web/dds_monitor.h"
#include "client/web/fleet_model.h"
#include "eventually.h"
#include "fleet.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

using test::eventually;

// The run id a server's log names when it becomes active ("server run X: active (epoch").
std::string active_run(test::ChildProcess& server) {
  std::smatch m;
  static const std::regex re("server run ([0-9a-f]{16}): active \\(epoch");
  const std::string log = server.output();
  return std::regex_search(log, m, re) ? m[1].str() : std::string();
}

}  // namespace

TEST(WebStandby, TheMonitorFollowsTheServerThatTookOverToTheEnd) {
  test::Fleet f({.domain = 44,
                 .scenario = "force_sensing",
                 .robot = "lwr1",
                 .roles = {"arm", "force"},
                 .speed = 50});
  client::web::FleetModel model;
  auto monitor = client::web::DdsMonitor::create({.domain_id = 44}, model);
  ASSERT_TRUE(monitor) << monitor.error().message;
  ASSERT_TRUE(f.start_server(0) && f.server(0)->wait_for_line("active (epoch", 20s));
  ASSERT_TRUE(f.start_server(1) && f.server(1)->wait_for_line("standby for", 20s));
  for (const auto& role : f.options().roles) ASSERT_TRUE(f.start_agent(role));
  ASSERT_TRUE(f.start_sim() && f.client().wait_for_server(30s));
  const std::string first = active_run(*f.server(0));
  ASSERT_FALSE(first.empty()) << f.server(0)->output();
  EXPECT_TRUE(eventually([&] { return model.fleet_json()["active_server"] == first; }))
      << model.fleet_json().dump();

  client::Timeouts t;
  t.total = 240s;
  auto handle =
      f.client().request(f.request("web-takeover", "force_sensing", "force-03.kvp"), {}, t);
  ASSERT_TRUE(handle);
  ASSERT_TRUE(handle->wait_for_status(
      [](const msg::ExecutionStatus& st) {
        return !msg::is_terminal(st.state) && st.in_flight.command_id != 0 &&
               st.executed.size() >= 3;
      },
      120s));
  EXPECT_TRUE(eventually([&] {
    auto j = model.request_json("web-takeover");
    return j && (*j)["server_incarnation"] == first;
  }));
  f.kill_server(SIGKILL, 0);
  auto outcome = handle->result().get();
  ASSERT_TRUE(outcome && outcome->succeeded()) << (outcome ? outcome->reason : "no outcome");
  ASSERT_TRUE(f.server(1)->wait_for_line("took over", 5s));
  const std::string second = active_run(*f.server(1));
  ASSERT_FALSE(second.empty());
  ASSERT_NE(first, second);

  // The page's model: the new active server, the request succeeded under it, every step done.
  EXPECT_TRUE(eventually([&] { return model.fleet_json()["active_server"] == second; }))
      << model.fleet_json().dump();
  ASSERT_TRUE(eventually([&] {
    auto j = model.request_json("web-takeover");
    return j && (*j)["state"] == "succeeded";
  })) << model.request_json("web-takeover").value_or(nlohmann::json()).dump();
  const auto j = *model.request_json("web-takeover");
  EXPECT_EQ(j["server_incarnation"], second);
  const auto final_status = handle->latest_status();
  ASSERT_TRUE(final_status);
  ASSERT_EQ(j["executed"].size(), final_status->executed.size());
  for (const auto& e : j["executed"]) EXPECT_EQ(e["state"], "done") << e.dump();
  EXPECT_GE(j["executed"].size(), 12u);  // grasp, lift, transfer, putDown for 3 containers
}
