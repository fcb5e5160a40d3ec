// The server's slot ring: the bounded instance keys of plans and statuses (slot_ring.h).

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "server/shell/slot_ring.h"

using kvp::server::SlotRing;

TEST(SlotRing, ARequestKeepsItsSlotAndDistinctLiveRequestsGetDistinctSlots) {
  SlotRing ring(2);
  const auto a = ring.slot("a");
  const auto b = ring.slot("b");
  EXPECT_NE(a, b);
  EXPECT_EQ(ring.slot("a"), a);
  ring.finished("a");
  EXPECT_EQ(ring.slot("a"), a);  // a finished request still owns its slot
  EXPECT_EQ(ring.slots(), 2u);
}

TEST(SlotRing, AFinishedSlotIsReusedOnlyAfterMoreThanKeptLaterRequestsFinished) {
  SlotRing ring(2);
  const auto first = ring.slot("r0");
  ring.finished("r0");
  ring.slot("r1");
  ring.finished("r1");
  ring.slot("r2");
  ring.finished("r2");  // three finished, kept = 2: r0's slot may now go
  const auto next = ring.slot("r3");
  EXPECT_EQ(next, first);
  EXPECT_EQ(ring.slots(), 3u);
  // r0 lost its slot: asking again gives it a fresh one (it is a new request to the ring).
  EXPECT_NE(ring.slot("r0"), first);
}

TEST(SlotRing, LiveRequestsAreNeverDisplacedAndTheKeySpaceIsBounded) {
  const size_t kept = 5, live = 3;
  SlotRing ring(kept);
  std::set<uint32_t> live_slots;
  for (size_t i = 0; i < live; ++i) live_slots.insert(ring.slot("live" + std::to_string(i)));
  for (int i = 0; i < 10000; ++i) {
    const auto id = "done" + std::to_string(i);
    const auto s = ring.slot(id);
    EXPECT_FALSE(live_slots.contains(s)) << id << " took a live request's slot " << s;
    ring.finished(id);
    ring.finished(id);  // a repeated terminal status changes nothing
  }
  EXPECT_LE(ring.slots(), kept + 1 + live);
  EXPECT_LE(ring.owners(), kept + 1 + live);
  for (size_t i = 0; i < live; ++i) {
    EXPECT_TRUE(live_slots.contains(ring.slot("live" + std::to_string(i))));
  }
}

TEST(SlotRing, TheLastKeptFinishedRequestsKeepTheirSlots) {
  const size_t kept = 4;
  SlotRing ring(kept);
  std::vector<uint32_t> slot_of;
  for (int i = 0; i < 50; ++i) {
    slot_of.push_back(ring.slot("r" + std::to_string(i)));
    ring.finished("r" + std::to_string(i));
  }
  // The last `kept` finished requests hold distinct slots, none taken over since.
  std::set<uint32_t> last(slot_of.end() - kept, slot_of.end());
  EXPECT_EQ(last.size(), kept);
  for (int i = 50 - static_cast<int>(kept); i < 50; ++i) {
    EXPECT_EQ(ring.slot("r" + std::to_string(i)), slot_of[i]);
  }
}
