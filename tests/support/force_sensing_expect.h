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

// From the status's executed steps (every step that ran, across plan revisions: a replanned or
// resumed request has steps of several revisions), not from the last plan's node ids.
inline void expect_truthful_force_sensing(const client::Result<client::Outcome>& outcome) {
  ASSERT_TRUE(outcome) << outcome.error().message;
  ASSERT_TRUE(outcome->succeeded()) << static_cast<int>(outcome->state) << ": " << outcome->reason;
  std::map<std::string, bool> taken;
  std::map<std::string, int> transfers;  // container -> transfers
  for (const auto& e : outcome->status.executed) {
    if (e.state != msg::NodeState::kDone) continue;  // a failed step did nothing
    if (!e.sensed.empty()) taken[e.sensed] = e.outcome.flag;
    if (e.action == "transferFast") {
      EXPECT_EQ(e.arguments.at(0), "c2");
    }
    if (e.action == "transferUpright") {
      EXPECT_NE(e.arguments.at(0), "c2");
    }
    if (e.action.starts_with("transfer")) transfers[e.arguments.at(0)] += 1;
  }
  ASSERT_EQ(taken.size(), 3u);
  EXPECT_TRUE(taken["isSpillable(c1)"]);
  EXPECT_FALSE(taken["isSpillable(c2)"]);
  EXPECT_TRUE(taken["isSpillable(c3)"]);
  for (const char* c : {"c1", "c2", "c3"}) EXPECT_EQ(transfers[c], 1) << c << " transferred";
}

}  // namespace kvp::test
