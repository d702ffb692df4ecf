// The flight node's memory of edge times by number and TEL_EDGES' count at a tick's instant on
// the wheel's clock (can/edge_neighbours.hpp).
#include <gtest/gtest.h>

#include "rwtacho/can/edge_neighbours.hpp"
#include "rwtacho/can/protocol.hpp"
#include "rwtacho/can/signal_codec.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

namespace {
KnownEdges edgesEvery(std::uint32_t first, std::uint32_t last, std::uint32_t t0, std::uint32_t gap) {
  KnownEdges k;
  for (std::uint32_t n = first; n <= last; ++n) {
    k.record(n, t0 + (n - first) * gap);
  }
  return k;
}
}  // namespace

TEST(EdgeNeighbours, TheCountAtAnInstantAfterTheLatchedTotal) {
  const KnownEdges k = edgesEvery(98, 104, 1000, 5450);  // edge 100 at 11 900
  // a latched total 100, read 16.3 ms before the instant 28 200: edges 101 (17 350), 102
  // (22 800) and 103 (28 250)... 103 not: it is 50 us after the instant
  const TickInstant t = k.countAt(28200, 100, 11900);
  EXPECT_EQ(t.step, 2);
  EXPECT_EQ(t.beforeUs, 1023U) << "5.4 ms: at least 1022 us";
  EXPECT_EQ(t.afterUs, 28250U - 28200U + 1U);
  EXPECT_EQ(t.instantUs, 28200U);
}

TEST(EdgeNeighbours, TheCountAtAnInstantBeforeTheLatchedTotal) {
  const KnownEdges k = edgesEvery(98, 104, 1000, 5450);
  const TickInstant t = k.countAt(11000, 101, 17350);  // read after the instant: 101 and 100 after it
  EXPECT_EQ(t.step, -2);
  EXPECT_EQ(t.beforeUs, 1023U);
  EXPECT_EQ(t.afterUs, 11900U - 11000U + 1U);
}

TEST(EdgeNeighbours, NotKnownWhenAnEdgeBetweenIsMissingOrAtTheInstant) {
  KnownEdges k = edgesEvery(98, 104, 1000, 5450);
  k.record(102, 22800);
  EXPECT_EQ(k.countAt(22800, 100, 11900).step, -128) << "an edge stamped at the instant's microsecond";
  KnownEdges gap;
  gap.record(100, 11900);
  gap.record(102, 22800);  // edge 101 not known (two edges in one counter frame, no edge events)
  EXPECT_EQ(gap.countAt(24200, 100, 11900).step, -128);
  EXPECT_EQ(gap.countAt(12000, 100, 11900).step, -128) << "the edge after the instant not known";
  gap.clear();
  EXPECT_EQ(gap.countAt(24200, 102, 22800).step, -128);
}

TEST(EdgeNeighbours, DistancesSaturateAndWrapWithTheWheelClock) {
  KnownEdges k;
  k.record(10, 0xFFFF00U);
  k.record(11, 0x000100U);  // after the 24-bit wrap
  TickInstant t = k.countAt(0xFFFFF0U, 10, 0xFFFF00U);
  EXPECT_EQ(t.step, 0);
  EXPECT_EQ(t.beforeUs, 0xF0U + 1U);
  EXPECT_EQ(t.afterUs, 0x110U + 1U);
  KnownEdges slow;
  slow.record(5, 1000);
  slow.record(6, 60000);
  t = slow.countAt(30000, 5, 1000);
  EXPECT_EQ(t.beforeUs, 1023U) << "29 ms: at least 1022 us";
  EXPECT_EQ(t.afterUs, 1023U);
}

TEST(EdgeNeighbours, EdgeEventsAreNumberedFromTheLastTotal) {
  KnownEdges k;
  k.record(0x10000U, 4000U);
  hal::CanFrame f = makeFrame(messageDef(Msg::WheelEdges, kWheelNode), 0);
  // edges 0x1_0001 and 0x1_0002 (16-bit numbers 0001, 0002) sent before the counter frame
  // that counts them, while the last total was 0x1_0000; the second 700 us later
  putUnsigned(f, wheel_edges::kFirstEdge, 0x0001U);
  putUnsigned(f, wheel_edges::kEdgeTime, 5000U);
  putUnsigned(f, wheel_edges::kNextDelta, 701U);
  k.recordEvents(f, 0x10000U);
  EXPECT_EQ(k.countAt(5500U, 0x10000U, 4000U).step, 1);
  EXPECT_EQ(k.countAt(5500U, 0x10000U, 4000U).afterUs, 201U);
  // a late event (edge 0xFFFF, before the total 0x1_0000) is numbered backwards
  putUnsigned(f, wheel_edges::kFirstEdge, 0xFFFFU);
  putUnsigned(f, wheel_edges::kEdgeTime, 3000U);
  putUnsigned(f, wheel_edges::kNextDelta, 0U);
  k.recordEvents(f, 0x10000U);
  EXPECT_EQ(k.countAt(3500U, 0x10000U, 4000U).step, -1);
}
