// Unit tests of the topic contract: conversions, validation, configuration.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <thread>

#include "idl/dds/typed.h"
#include "idl/msg/convert.h"
#include "idl/msg/validate.h"
#include "samples.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

template <class M>
M round_trip(const M& in) {
  typename msg::Topic<M>::C c{};
  msg::to_c(in, c);
  M out = msg::from_c(c);
  dds_sample_free(&c, &msg::Topic<M>::descriptor(), DDS_FREE_CONTENTS);
  return out;
}

}  // namespace

TEST(Convert, EveryTypeRoundTrips) {
  EXPECT_EQ(round_trip(test::sample_world("w")), test::sample_world("w"));
  EXPECT_EQ(round_trip(test::sample_request("r")), test::sample_request("r"));
  EXPECT_EQ(round_trip(test::sample_plan("p")), test::sample_plan("p"));
  EXPECT_EQ(round_trip(test::sample_command("c")), test::sample_command("c"));
  EXPECT_EQ(round_trip(test::sample_result("s")), test::sample_result("s"));
  EXPECT_EQ(round_trip(test::sample_status("e")), test::sample_status("e"));
  EXPECT_EQ(round_trip(test::sample_agent("a")), test::sample_agent("a"));
  EXPECT_EQ(round_trip(test::sample_cancel("x")), test::sample_cancel("x"));
  EXPECT_EQ(round_trip(msg::Plan{}), msg::Plan{});  // empty strings and sequences
}

TEST(Validate, SamplesAreValid) {
  EXPECT_TRUE(msg::validate(test::sample_world("w")));
  EXPECT_TRUE(msg::validate(test::sample_request("r")));
  EXPECT_TRUE(msg::validate(test::sample_plan("p")));
  EXPECT_TRUE(msg::validate(test::sample_command("c")));
  EXPECT_TRUE(msg::validate(test::sample_result("s")));
  EXPECT_TRUE(msg::validate(test::sample_status("e")));
  EXPECT_TRUE(msg::validate(test::sample_agent("a")));
  EXPECT_TRUE(msg::validate(test::sample_cancel("x")));
}

TEST(Validate, RejectsOutOfRangeEnumsWithTheField) {
  auto plan = test::sample_plan("p");
  plan.nodes[2].role = static_cast<msg::Role>(9);
  auto v = msg::validate(plan);
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("plan.nodes[2].role"), std::string::npos) << v.error();
  EXPECT_NE(v.error().find("out of range"), std::string::npos) << v.error();

  auto status = test::sample_status("e");
  status.state = static_cast<msg::RequestState>(8);
  EXPECT_FALSE(msg::validate(status));
  auto result = test::sample_result("s");
  result.outcome.kind = static_cast<msg::OutcomeKind>(3);
  EXPECT_FALSE(msg::validate(result));
}

TEST(Validate, RejectsEmptyIds) {
  auto request = test::sample_request("");
  auto v = msg::validate(request);
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("request_id"), std::string::npos) << v.error();
  EXPECT_FALSE(msg::validate(test::sample_command("")));
  EXPECT_FALSE(msg::validate(test::sample_cancel("")));
  auto cmd = test::sample_command("r");
  cmd.command_id = 0;
  EXPECT_FALSE(msg::validate(cmd));
}

TEST(Validate, RejectsNanAndNonUnitPoses) {
  auto world = test::sample_world("w");
  world.objects[0].pose.position.x = std::numeric_limits<double>::quiet_NaN();
  auto v = msg::validate(world);
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("block1"), std::string::npos) << v.error();
  world = test::sample_world("w");
  world.objects[0].pose.orientation = {0, 0, 0, 2};
  EXPECT_FALSE(msg::validate(world));
  world = test::sample_world("w");
  world.robots[0].base_pose.theta = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(msg::validate(world));
}

TEST(Validate, RejectsBrokenTreesAndTrajectories) {
  auto plan = test::sample_plan("p");
  plan.nodes[3].edges[0].child = 1;  // back edge: a cycle
  EXPECT_FALSE(msg::validate(plan));
  plan = test::sample_plan("p");
  plan.nodes[2].motion.joints.points[1].positions.pop_back();
  EXPECT_FALSE(msg::validate(plan));
  plan = test::sample_plan("p");
  plan.nodes[2].motion.joints.points[1].time_from_start = -1;
  EXPECT_FALSE(msg::validate(plan));
  plan = test::sample_plan("p");
  plan.nodes[1].sensed.clear();  // a branch must say what it decides on
  EXPECT_FALSE(msg::validate(plan));
  plan = test::sample_plan("p");
  plan.nodes[0].edges.push_back({{}, 5});  // an action has exactly one successor
  EXPECT_FALSE(msg::validate(plan));
}

TEST(Validate, RejectsOversizedRequests) {
  auto request = test::sample_request("r");
  request.problem.assign(msg::kMaxTextBytes + 1, 'x');
  EXPECT_FALSE(msg::validate(request));
}

TEST(Config, EmbeddedLoopbackMatchesDeployFile) {
  std::ifstream in(KVP_LOOPBACK_XML);
  ASSERT_TRUE(in) << KVP_LOOPBACK_XML;
  std::stringstream text;
  text << in.rdbuf();
  // Compare without comments, the XML declaration and white space.
  auto normalise = [](std::string s) {
    s = std::regex_replace(s, std::regex("<!--[\\s\\S]*?-->"), "");
    s = std::regex_replace(s, std::regex("<\\?xml[^>]*\\?>"), "");
    s = std::regex_replace(s, std::regex(">\\s+<"), "><");
    return std::regex_replace(s, std::regex("^\\s+|\\s+$"), "");
  };
  EXPECT_EQ(normalise(text.str()), normalise(dds::loopback_config()));
  EXPECT_NE(dds::loopback_config().find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(dds::loopback_config().find("<AllowMulticast>false"), std::string::npos);
}

TEST(Config, RejectsDomainIdsBeyondThePortRange) {
  auto p = dds::Participant::create({.domain_id = 231});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("domain id"), std::string::npos);
}
