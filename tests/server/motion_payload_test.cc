// The motion payload codec: exact round trips, and clear errors on anything else.
#include "server/core/motion_payload.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace kvp::server::core {
namespace {

MotionPayload sample_motion() {
  MotionPayload m;
  m.base_goal = {0.5000000000000001, -0.17, std::numbers::pi / 3};
  m.base = {{0.0, {0.0, -1.0, 0.0}}, {2.5, {0.5, -0.17, 1.0471975511965976}}};
  m.joint_names = {"katana_motor1_pan_joint", "katana_motor2_lift_joint"};
  m.arm = {{0.0, {0.0, 2.0}}, {0.1, {-1e-17, 1.9999}}, {1.25, {0.3, -0.135228}}};
  return m;
}

TEST(MotionPayload, RoundTripIsExact) {
  const MotionPayload m = sample_motion();
  const std::string text = encode_motion(m);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_TRUE(is_motion_payload(text));
  auto back = decode_motion(text);
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(*back, m);
}

TEST(MotionPayload, BaseOnlyRoundTrips) {
  MotionPayload m;
  m.base_goal = {1.0, 2.0, -0.5};
  const std::string text = encode_motion(m);
  EXPECT_EQ(text, "motion 1 base 1 2 -0.5");
  auto back = decode_motion(text);
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(*back, m);
  EXPECT_TRUE(back->arm.empty());
}

TEST(MotionPayload, GarbageIsAnErrorSayingWhy) {
  const std::string good = encode_motion(sample_motion());
  struct Case {
    std::string text;
    std::string says;
  };
  const Case cases[] = {
      {"", "missing"},
      {"motion 1 base 0.1\t0.2 0.3", "a tab"},
      {"trajectory 1 base 0 0 0", "not 'motion'"},
      {"motion 2 base 0 0 0", "version 2"},
      {"motion 1 base 0 zero 0", "'zero' is not a number"},
      {"motion 1 base 0 0", "missing base pose"},
      {"motion 1 base 0 0 nan", "not finite"},
      {"motion 1 base 0 0 0 joints 1 j arm 2 0 0.5 0 0.7", "time 0 not after 0"},
      {"motion 1 base 0 0 0 joints 2 a b arm 1 0 0.5", "missing arm point 0 value 1"},
      {"motion 1 base 0 0 0 joints 1 a arm 1 0 0.5 extra", "unexpected 'extra'"},
      {"motion 1 base 0 0 0 joints 1 a", "missing 'arm'"},
      {good.substr(0, good.rfind(' ')), "missing arm point 2 value 1"},
      {good + "\n", "line break"},
  };
  for (const auto& c : cases) {
    auto r = decode_motion(c.text);
    ASSERT_FALSE(r.has_value()) << "accepted: " << c.text;
    EXPECT_NE(r.error().find(c.says), std::string::npos) << c.text << " -> " << r.error();
    EXPECT_TRUE(r.error().starts_with("motion payload: ")) << r.error();
  }
}

}  // namespace
}  // namespace kvp::server::core
