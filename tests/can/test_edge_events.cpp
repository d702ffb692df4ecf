// WHEEL_EDGES frames numbered in the flight node's register (can/edge_events.hpp).
#include <gtest/gtest.h>

#include "rwtacho/can/edge_events.hpp"
#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {
namespace {

hal::CanFrame edges(std::uint32_t first, std::uint32_t timeUs, std::uint32_t nextDelta) {
  hal::CanFrame f = makeFrame(messageDef(Msg::WheelEdges, kWheelNode), 0U);
  putUnsigned(f, wheel_edges::kFirstEdge, first);
  putUnsigned(f, wheel_edges::kEdgeTime, timeUs);
  putUnsigned(f, wheel_edges::kNextDelta, nextDelta);
  return f;
}

TEST(EdgeEvents, AFrameOfTwoEdgesAfterTheTotalGivesBothInTheRegistersNumbering) {
  EdgeEvent e[2];
  // the node's register is 500 while it holds the wheel's total 70'000 (0x11170: low 16 0x1170)
  ASSERT_EQ(edgesToCount(edges(0x1171U, 1'000U, 5'001U), 500U, 70'000U, e), 2U);
  EXPECT_EQ(e[0].seq, 501U);
  EXPECT_EQ(e[0].timeUs, 1'000U);
  EXPECT_EQ(e[1].seq, 502U);
  EXPECT_EQ(e[1].timeUs, 6'000U);
}

TEST(EdgeEvents, TheNumbersAndTheTimeWrap) {
  EdgeEvent e[2];
  // total 0x1FFFF (low 16 0xFFFF); the frame's first edge is 0x0000, i.e. the total + 1; the
  // second edge's time passes 2^24 us
  ASSERT_EQ(edgesToCount(edges(0x0000U, 0xFFFFF0U, 0x21U), 7U, 0x1FFFFU, e), 2U);
  EXPECT_EQ(e[0].seq, 8U);
  EXPECT_EQ(e[1].seq, 9U);
  EXPECT_EQ(e[1].timeUs, 0x10U);
}

TEST(EdgeEvents, EdgesTheRegisterCountedAlreadyAreLeftOut) {
  EdgeEvent e[2];
  EXPECT_EQ(edgesToCount(edges(100U, 5U, 0U), 40U, 100U, e), 0U) << "the total's own last edge";
  EXPECT_EQ(edgesToCount(edges(90U, 5U, 0U), 40U, 100U, e), 0U) << "a late frame";
  ASSERT_EQ(edgesToCount(edges(100U, 5U, 11U), 40U, 100U, e), 1U) << "one of the two is new";
  EXPECT_EQ(e[0].seq, 41U);
  EXPECT_EQ(e[0].timeUs, 15U);
  ASSERT_EQ(edgesToCount(edges(101U, 5U, 0U), 40U, 100U, e), 1U) << "one edge, no delta";
  EXPECT_EQ(e[0].seq, 41U);
}

}  // namespace
}  // namespace rwtacho::can
