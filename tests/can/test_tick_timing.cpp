// The flight node's tick-timing measurement (can/tick_timing.hpp).
#include <gtest/gtest.h>

#include "rwtacho/can/tick_timing.hpp"

namespace rwtacho::can {
namespace {

TEST(TickTiming, ALateWakeUpWithoutNewFramesCountsOnlyTheFramesDistance) {
  // the guest stalls from 1'000 to 9'000 us; the tick due at 5'000 runs at 9'000 and latches the
  // frame of 1'000 (the wheel stalled too): the boundary is 4'000 us early, plus one period. The
  // former measure (lateness 4'000 + frame age 8'000 + period) said 13'000.
  EXPECT_EQ(boundaryTimingUs(5'000U, 1'000U, 1'000U), 5'000U);
}

TEST(TickTiming, AFrameAfterTheNominalInstantCountsToo) {
  // the tick ran late and the node had read a frame from after its nominal instant
  EXPECT_EQ(boundaryTimingUs(5'000U, 7'500U, 1'000U), 3'500U);
  EXPECT_EQ(boundaryTimingUs(5'000U, 5'000U, 1'000U), 1'000U);
}

TEST(TickTiming, PercentilesAreUpperBinEdges) {
  TickTimingStats s;
  EXPECT_EQ(s.percentileUs(500U), 0U);
  for (int i = 0; i < 98; ++i) {
    s.record(1'500U);  // bin 1 ms .. 2 ms
  }
  s.record(12'300U);
  s.record(40'000U);
  EXPECT_EQ(s.count(), 100U);
  EXPECT_EQ(s.maxUs(), 40'000U);
  EXPECT_EQ(s.percentileUs(500U), 2'000U);
  EXPECT_EQ(s.percentileUs(980U), 2'000U);
  EXPECT_EQ(s.percentileUs(990U), 13'000U);
  EXPECT_EQ(s.percentileUs(1000U), 41'000U);
}

TEST(TickTiming, TimingsBeyondTheLastBinReportTheLargest) {
  TickTimingStats s;
  s.record(386'682U);
  s.record(300'000U);
  EXPECT_EQ(s.percentileUs(500U), 386'682U);
  EXPECT_EQ(s.maxUs(), 386'682U);
}

// TEL_TIMING's offset: signed, the latched total's receive time minus the nominal tick,
// saturated to the signal's 24 bits.
TEST(TickTiming, TheBoundaryOffsetIsSignedAndSaturates) {
  EXPECT_EQ(boundaryOffsetUs(5'000U, 3'500U), -1'500);
  EXPECT_EQ(boundaryOffsetUs(5'000U, 7'000U), 2'000);
  EXPECT_EQ(boundaryOffsetUs(20'000'000U, 1'000U), -(1 << 23));
  EXPECT_EQ(boundaryOffsetUs(1'000U, 20'000'000U), (1 << 23) - 1);
}

}  // namespace
}  // namespace rwtacho::can
