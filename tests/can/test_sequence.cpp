// Rolling sequence accounting: loss, duplicates and reordering apart.
#include <gtest/gtest.h>

#include "rwtacho/can/sequence.hpp"

using rwtacho::can::SequenceTracker;
using rwtacho::can::SeqVerdict;

TEST(SequenceTracker, InOrderAcrossTheWrap) {
  SequenceTracker t;
  EXPECT_EQ(t.accept(254), SeqVerdict::First);
  EXPECT_EQ(t.accept(255), SeqVerdict::InOrder);
  EXPECT_EQ(t.accept(0), SeqVerdict::InOrder);
  EXPECT_EQ(t.lost() + t.duplicates() + t.reordered(), 0U);
}

TEST(SequenceTracker, CountsAGapAsTheFramesMissing) {
  SequenceTracker t;
  t.accept(10);
  EXPECT_EQ(t.accept(14), SeqVerdict::Gap);
  EXPECT_EQ(t.lost(), 3U);
  EXPECT_EQ(t.accept(15), SeqVerdict::InOrder);
}

TEST(SequenceTracker, DuplicatesAndLateFramesAreNotLosses) {
  SequenceTracker t;
  t.accept(10);
  t.accept(12);  // 11 lost so far
  EXPECT_EQ(t.accept(12), SeqVerdict::Duplicate);
  EXPECT_EQ(t.accept(11), SeqVerdict::Reordered);  // 11 arrives late
  EXPECT_EQ(t.accept(13), SeqVerdict::InOrder);
  EXPECT_EQ(t.lost(), 1U);
  EXPECT_EQ(t.duplicates(), 1U);
  EXPECT_EQ(t.reordered(), 1U);
  EXPECT_EQ(t.received(), 5U);
}
