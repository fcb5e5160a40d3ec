// kvp-web's monitor-only participant over real loopback DDS (domains 41..43): it writes
// nothing, it follows the strongest (active) server's statuses, and it sees agents come and go.
#include "client/web/dds_monitor.h"

#include <gtest/gtest.h>

#include <optional>
#include <thread>

#include "eventually.h"
#include "idl/dds/typed.h"
#include "plan_gen.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

using test::eventually;

template <class M>
bool no_writer_matched(const dds::Participant& p) {
  auto profile = msg::Topic<M>::qos();
  profile.liveliness_lease = 0;
  auto r = dds::Reader<M>::create(p, profile);
  if (!r) return false;
  // Give discovery the time the positive control below needed, twice over.
  std::this_thread::sleep_for(500ms);
  auto n = r->matched_writers();
  return n && *n == 0;
}

}  // namespace

TEST(WebMonitor, WritesNothingOnAnyTopic) {
  client::web::FleetModel model;
  auto monitor = client::web::DdsMonitor::create({.domain_id = 41}, model);
  ASSERT_TRUE(monitor) << monitor.error().message;
  auto p = dds::Participant::create({.domain_id = 41}).value();
  // Positive control: the monitor's reader matches our status writer and takes its sample, so
  // discovery between the two participants is complete.
  auto w = dds::Writer<msg::ExecutionStatus>::create(p).value();
  ASSERT_TRUE(w.wait_for_readers(1, 30s));
  ASSERT_TRUE(w.write(test::web::status_of("probe", 1, msg::RequestState::kExecuting, 1)));
  ASSERT_TRUE(eventually([&] { return model.request_json("probe").has_value(); }));
  EXPECT_TRUE(no_writer_matched<msg::PlanRequest>(p));
  EXPECT_TRUE(no_writer_matched<msg::Cancel>(p));
  EXPECT_TRUE(no_writer_matched<msg::StepCommand>(p));
  EXPECT_TRUE(no_writer_matched<msg::Plan>(p));
  EXPECT_TRUE(no_writer_matched<msg::WorldState>(p));
  EXPECT_TRUE(no_writer_matched<msg::AgentStatus>(p));
  EXPECT_TRUE(no_writer_matched<msg::ServerPresence>(p));
  EXPECT_TRUE(no_writer_matched<msg::StepResult>(p));
}

TEST(WebMonitor, FollowsTheStrongestServersStatusesAfterATakeover) {
  client::web::FleetModel model;
  auto monitor = client::web::DdsMonitor::create({.domain_id = 42}, model);
  ASSERT_TRUE(monitor) << monitor.error().message;
  // Two server runs, each its own participant; the one taking over writes with a higher
  // ownership strength (its epoch), the old one, cut off, keeps writing.
  auto old_p = dds::Participant::create({.domain_id = 42}).value();
  auto new_p = dds::Participant::create({.domain_id = 42}).value();
  auto strength = [](int s) {
    auto q = msg::Topic<msg::ExecutionStatus>::qos();
    q.ownership_strength = s;
    return q;
  };
  auto old_w = dds::Writer<msg::ExecutionStatus>::create(old_p, strength(1)).value();
  auto new_w = dds::Writer<msg::ExecutionStatus>::create(new_p, strength(2)).value();
  ASSERT_TRUE(old_w.wait_for_readers(1, 30s));
  ASSERT_TRUE(new_w.wait_for_readers(1, 30s));
  auto s = test::web::status_of("job", 5, msg::RequestState::kExecuting, 10);
  s.server_incarnation = 1;
  s.progress = 0.25f;
  ASSERT_TRUE(old_w.write(s));
  auto progress = [&] {
    auto d = model.request_json("job");
    return d ? (*d)["progress"].get<double>() : -1.0;
  };
  ASSERT_TRUE(eventually([&] { return progress() == 0.25; }));
  s.server_incarnation = 2;
  s.progress = 0.5f;
  s.stamp = {11, 0};
  ASSERT_TRUE(new_w.write(s));
  ASSERT_TRUE(eventually([&] { return progress() == 0.5; }));
  // The cut-off server's later samples are not heard while the stronger writer lives.
  s.server_incarnation = 1;
  s.progress = 0.9f;
  s.stamp = {12, 0};
  ASSERT_TRUE(old_w.write(s));
  s.server_incarnation = 2;
  s.progress = 0.75f;
  s.stamp = {13, 0};
  ASSERT_TRUE(new_w.write(s));
  ASSERT_TRUE(eventually([&] { return progress() == 0.75; }));
  EXPECT_EQ(model.request_json("job")->at("server_incarnation"), "0000000000000002");
}

TEST(WebMonitor, SeesAgentsHeartbeatsAndTheirLoss) {
  client::web::FleetModel model;
  auto monitor = client::web::DdsMonitor::create({.domain_id = 43}, model);
  ASSERT_TRUE(monitor) << monitor.error().message;
  std::optional<dds::Participant> agent_p = dds::Participant::create({.domain_id = 43}).value();
  std::optional<dds::Writer<msg::AgentStatus>> w =
      dds::Writer<msg::AgentStatus>::create(*agent_p).value();
  msg::AgentStatus a;
  a.robot_id = "lwr1";
  a.role = msg::Role::kArm;
  a.agent_incarnation = 3;
  a.heartbeat_period = 0.2;
  a.actions = {"grasp"};
  auto alive = [&]() -> std::optional<bool> {
    auto f = model.fleet_json();
    if (f["agents"].empty()) return std::nullopt;
    return f["agents"][0]["alive"].get<bool>();
  };
  ASSERT_TRUE(eventually([&] {
    (void)w->write(a);
    return alive() == true;
  }));
  // The agent process dies: its writer's liveliness (1 s lease) is lost.
  w.reset();
  agent_p.reset();
  EXPECT_TRUE(eventually([&] { return alive() == false; }));
}
