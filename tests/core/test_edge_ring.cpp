// EdgeRing and CaptureClock (include/rwtacho/core/edge_ring.hpp, capture_clock.hpp): every
// edge reaches the task, in order, a full ring drops and counts, indices wrap at 2^32, a 16-bit
// timer is extended to 64 bits.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/capture_clock.hpp"
#include "rwtacho/core/edge_ring.hpp"

using rwtacho::core::CaptureClock;
using rwtacho::core::CapturedEdge;
using rwtacho::core::EdgeRing;

TEST_GROUP(EdgeRing){};

TEST(EdgeRing, EveryEdgeArrivesInOrder) {
  EdgeRing<8> ring;
  CapturedEdge e{0U, 0U};
  CHECK_FALSE(ring.peek(e));
  for (std::uint32_t round = 0U; round < 100U; ++round) {  // many laps: head/tail wrap the slots
    for (std::uint32_t i = 0U; i < 5U; ++i) {
      ring.ISR_push(round * 5U + i + 1U, 1000U * round + i);
    }
    for (std::uint32_t i = 0U; i < 5U; ++i) {
      CHECK_TRUE(ring.peek(e));
      CHECK_EQUAL(round * 5U + i + 1U, e.seq);
      CHECK_EQUAL(1000U * round + i, e.captureTicks);
      ring.pop();
    }
    CHECK_FALSE(ring.peek(e));
  }
  CHECK_EQUAL(0U, ring.dropped());
}

TEST(EdgeRing, AFullRingDropsTheNewEdgeAndCountsIt) {
  EdgeRing<4> ring;
  for (std::uint32_t i = 1U; i <= 6U; ++i) {
    ring.ISR_push(i, i * 10U);
  }
  CHECK_EQUAL(2U, ring.dropped());
  CapturedEdge e{0U, 0U};
  for (std::uint32_t i = 1U; i <= 4U; ++i) {  // the oldest four survive, none overwritten
    CHECK_TRUE(ring.peek(e));
    CHECK_EQUAL(i, e.seq);
    ring.pop();
  }
  CHECK_FALSE(ring.peek(e));
  ring.ISR_push(7U, 70U);  // room again; the gap 5..6 shows in the sequence numbers
  CHECK_TRUE(ring.peek(e));
  CHECK_EQUAL(7U, e.seq);
}

TEST_GROUP(CaptureClock){};

TEST(CaptureClock, SixteenBitTimerWorkedExample) {
  CaptureClock c;
  c.configure(16U);
  CHECK_EQUAL(65'520U, c.extend(0xFFF0U));
  CHECK_EQUAL(65'552U, c.extend(0x0010U));
  CHECK_EQUAL(65'552U + 65'535U, c.extend(0x000FU));  // just under one wrap later
}

TEST(CaptureClock, ThirtyTwoBitWrap) {
  CaptureClock c;
  c.configure(32U);
  CHECK_EQUAL(0xFFFFFFFFULL, c.extend(0xFFFFFFFFU));
  CHECK_EQUAL(0x100000004ULL, c.extend(4U));
  c.reset();
  CHECK_EQUAL(9U, c.extend(9U));  // a new origin after reset
}
