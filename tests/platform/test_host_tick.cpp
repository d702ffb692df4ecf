// platform/host's sampling tick: a thread on absolute deadlines. Its period is checked against
// the flight core's range, and a long period does not wrap the deadline (issue 8, item 10).
#include <cstdint>
#include <gtest/gtest.h>

#include "rwtacho/platform/platform.hpp"

namespace {

using rwtacho::hal::HalStatus;

// Before issue 8: start(100) was accepted (a 100 us thread tick).
TEST(HostTick, RefusesPeriodsBelowTheCoresShortestSamplePeriod) {
  auto& tick = rwtacho::platform::samplingTick();
  EXPECT_EQ(tick.start(100U), HalStatus::InvalidArgument);
  EXPECT_EQ(tick.start(999U), HalStatus::InvalidArgument);
  ASSERT_EQ(tick.start(1'000U), HalStatus::Ok);
  std::uint32_t seq = 0U;
  EXPECT_EQ(tick.waitForTick(0U, 1'000'000U, seq), HalStatus::Ok);
  EXPECT_EQ(tick.stop(), HalStatus::Ok);
}

// periodUs * 1000 overflows a 32-bit long above 2.147 s; the deadline is advanced in seconds and
// nanoseconds separately, so a 2.2 s tick does not come early (on a 64-bit host the old code was
// right too; the split is what makes it right on a 32-bit one).
TEST(HostTick, LongPeriodDoesNotTickEarly) {
  auto& tick = rwtacho::platform::samplingTick();
  ASSERT_EQ(tick.start(2'200'000U), HalStatus::Ok);
  std::uint32_t seq = 0U;
  (void)tick.waitForTick(0U, 0U, seq);  // the current tick number (0 if it never ticked)
  EXPECT_EQ(tick.waitForTick(seq, 200'000U, seq), HalStatus::Timeout);
  EXPECT_EQ(tick.stop(), HalStatus::Ok);
}

}  // namespace
