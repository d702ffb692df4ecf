// TickLatch (include/rwtacho/core/pulse_counter.hpp): the sampling tick's ISR latch.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "fakes/counting_critical_section.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "target_sync.hpp"

using rwtacho::core::CriticalSectionSync;
using rwtacho::core::PulseCounter;
using rwtacho::core::TickLatch;
using rwtacho::core::TickSample;
using rwtacho::fakes::CountingCriticalSection;
using rwtacho::fakes::IsrScope;
using rwtacho::testing::TargetSync;

TEST_GROUP(TickLatch){void setup() override{CountingCriticalSection::reset();
}
}
;

TEST(TickLatch, BeforeAnyTickReadsTickZero) {
  const TickLatch<TargetSync> latch;
  const TickSample s = latch.read();
  CHECK_TRUE(s.consistent);
  UNSIGNED_LONGS_EQUAL(0U, s.tickSeq);
  UNSIGNED_LONGS_EQUAL(0U, s.counterRaw);
}

TEST(TickLatch, EachTickIncrementsTheSequenceAndLatchesTheCounter) {
  TickLatch<TargetSync> latch;
  for (std::uint32_t i = 1U; i <= 100U; ++i) {
    latch.ISR_onTick(i * 7U + 3U);
    const TickSample s = latch.read();
    CHECK_TRUE(s.consistent);
    UNSIGNED_LONGS_EQUAL(i, s.tickSeq);
    UNSIGNED_LONGS_EQUAL(i * 7U + 3U, s.counterRaw);
  }
}

TEST(TickLatch, LatchesTheCounterAtTheTickNotAtTheRead) {
  // The sample boundary is the timer's instant: edges after the tick belong to the next sample.
  PulseCounter<TargetSync> counter;
  TickLatch<TargetSync> latch;
  for (int i = 0; i < 5; ++i) {
    counter.ISR_onEdge();
  }
  latch.ISR_onTick(counter.ISR_total());
  for (int i = 0; i < 3; ++i) {
    counter.ISR_onEdge();  // the task is late; these edges arrive before it reads
  }
  const TickSample s = latch.read();
  UNSIGNED_LONGS_EQUAL(5U, s.counterRaw);
  UNSIGNED_LONGS_EQUAL(8U, counter.total());
}

TEST(TickLatch, ReadIsRepeatableWithoutNewTicks) {
  TickLatch<TargetSync> latch;
  latch.ISR_onTick(42U);
  const TickSample a = latch.read();
  const TickSample b = latch.read();
  UNSIGNED_LONGS_EQUAL(a.tickSeq, b.tickSeq);
  UNSIGNED_LONGS_EQUAL(a.counterRaw, b.counterRaw);
}

TEST(TickLatch, CriticalSectionPolicyMasksOnlyOnTheTaskSide) {
  TickLatch<CriticalSectionSync<CountingCriticalSection>> latch;
  {
    const IsrScope isr;
    latch.ISR_onTick(9U);
    latch.ISR_onTick(11U);
  }
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::entered);
  const TickSample s = latch.read();
  CHECK_TRUE(s.consistent);
  UNSIGNED_LONGS_EQUAL(2U, s.tickSeq);
  UNSIGNED_LONGS_EQUAL(11U, s.counterRaw);
  UNSIGNED_LONGS_EQUAL(1U, CountingCriticalSection::entered);
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::depth);
}

// Issue 8 item 5: the documented tick ISR body, `latch.ISR_onTick(counter.ISR_total())`, reads
// the edge counter without the critical section (an RTOS guard such as taskENTER_CRITICAL is
// illegal in an interrupt). Before the fix the tick ISR read `total()`, the task-side read, and
// took the guard once per tick.
TEST(TickLatch, TickIsrReadsTheEdgeCounterWithoutTheGuard) {
  PulseCounter<CriticalSectionSync<CountingCriticalSection>> counter;
  TickLatch<CriticalSectionSync<CountingCriticalSection>> latch;
  {
    const IsrScope isr;
    for (std::uint32_t tick = 1U; tick <= 3U; ++tick) {
      for (std::uint32_t e = 0U; e < 30U; ++e) {
        counter.ISR_onEdge();
      }
      latch.ISR_onTick(counter.ISR_total());
    }
  }
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::takenInIsr);
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::entered);
  const TickSample s = latch.read();  // the task side takes it, once
  UNSIGNED_LONGS_EQUAL(3U, s.tickSeq);
  UNSIGNED_LONGS_EQUAL(90U, s.counterRaw);
  UNSIGNED_LONGS_EQUAL(1U, CountingCriticalSection::entered);
}
