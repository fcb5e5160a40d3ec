#pragma once
// What a FORCE SENSING run must show, shared by the plain, secured and attacked end-to-end tests:
// the request SUCCEEDED and took the branches the simulator's truth selects
// (deploy/scenarios/force_sensing.yaml: c1 and c3 spillable, c2 not), with matching transfers
// (upright for the spillable ones, fast for the other). Header-only: the including test links
// GoogleTest and the client library.

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "client/client.h"

namespace kvp::test {

inline void expect_truthful_force_sensing(const client::Result<client::Outcome>& outcome) {
  ASSERT_TRUE(outcome) << outcome.error().message;
  ASSERT_TRUE(outcome->succeeded()) << static_cast<int>(outcome->state) << ": " << outcome->reason;
  ASSERT_TRUE(outcome->plan);
  const auto& plan = *outcome->plan;
  std::map<std::string, bool> taken;
  for (const auto& b : outcome->status.branches) {
    for (const auto& n : plan.nodes) {
      if (n.step_id == b.step_id) taken[n.sensed] = b.outcome.flag;
    }
  }
  ASSERT_EQ(taken.size(), 3u);
  EXPECT_TRUE(taken["isSpillable(c1)"]);
  EXPECT_FALSE(taken["isSpillable(c2)"]);
  EXPECT_TRUE(taken["isSpillable(c3)"]);
  std::map<uint32_t, msg::NodeState> states;
  for (const auto& n : outcome->status.nodes) states[n.step_id] = n.state;
  for (const auto& n : plan.nodes) {
    if (states[n.step_id] != msg::NodeState::kDone) continue;
    if (n.action == "transferFast") {
      EXPECT_EQ(n.arguments[0], "c2");
    }
    if (n.action == "transferUpright") {
      EXPECT_NE(n.arguments[0], "c2");
    }
  }
}

}  // namespace kvp::test
