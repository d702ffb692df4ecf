// PulseCounter (include/rwtacho/core/pulse_counter.hpp): the tacho-edge ISR side.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "fakes/counting_critical_section.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/model/fixed_point.hpp"
#include "target_sync.hpp"

using rwtacho::core::CriticalSectionSync;
using rwtacho::core::PulseCounter;
using rwtacho::fakes::CountingCriticalSection;
using rwtacho::fakes::IsrScope;
using rwtacho::testing::TargetSync;

namespace {

// The real operations of the target's policy (AtomicSync, or the CS policy on a Cortex-M0), with the total preset near
// the wrap through the policy's own ISR_store (reaching 2^32 edges one by one would take seconds).
constexpr std::uint32_t kPreset = 0xFFFFFFFDU;  // 2^32 - 3
struct NearWrapTargetSync {
  class Word : public TargetSync::Word {
   public:
    Word() { ISR_store(kPreset); }
  };
  using Pair = TargetSync::Pair;
};
struct NearWrapCsSync {
  class Word : public CriticalSectionSync<CountingCriticalSection>::Word {
   public:
    Word() { ISR_store(kPreset); }
  };
  using Pair = CriticalSectionSync<CountingCriticalSection>::Pair;
};

template <typename Counter>
void expectWrapsAt2Pow32(Counter& c) {
  const std::uint32_t before = c.total();
  LONGS_EQUAL(kPreset, before);
  for (int i = 0; i < 5; ++i) {
    c.ISR_onEdge();
  }
  // 2^32 - 3 + 5 = 2^32 + 2: the total wraps to 2, and the task's wrapping difference is 5
  UNSIGNED_LONGS_EQUAL(2U, c.total());
  UNSIGNED_LONGS_EQUAL(5U, rwtacho::fx::wrappingDelta(c.total(), before, 32U));
}

}  // namespace

TEST_GROUP(PulseCounter){void setup() override{CountingCriticalSection::reset();
}
}
;

TEST(PulseCounter, StartsAtZeroAndCountsEveryEdge) {
  PulseCounter<TargetSync> c;
  UNSIGNED_LONGS_EQUAL(0U, c.total());
  for (std::uint32_t i = 1U; i <= 1000U; ++i) {
    c.ISR_onEdge();
    UNSIGNED_LONGS_EQUAL(i, c.total());
  }
}

TEST(PulseCounter, WrapsAt2Pow32) {
  PulseCounter<NearWrapTargetSync> c;
  expectWrapsAt2Pow32(c);
}

TEST(PulseCounter, WrapsAt2Pow32WithCriticalSectionSync) {
  PulseCounter<NearWrapCsSync> c;
  expectWrapsAt2Pow32(c);
}

TEST(PulseCounter, CapturedEdgeSnapshotHoldsTotalAndCaptureTime) {
  PulseCounter<TargetSync> c;
  c.ISR_onEdge();
  c.ISR_onEdge();
  c.ISR_onEdgeCaptured(123456U);
  const rwtacho::core::PairRead r = c.lastCapture();
  CHECK_TRUE(r.ok);
  UNSIGNED_LONGS_EQUAL(3U, c.total());       // captured edges count like plain ones
  UNSIGNED_LONGS_EQUAL(3U, r.value.a);       // the total at the captured edge
  UNSIGNED_LONGS_EQUAL(123456U, r.value.b);  // its capture time

  c.ISR_onEdge();  // a plain edge moves the total, not the last capture
  const rwtacho::core::PairRead r2 = c.lastCapture();
  UNSIGNED_LONGS_EQUAL(4U, c.total());
  UNSIGNED_LONGS_EQUAL(3U, r2.value.a);
  UNSIGNED_LONGS_EQUAL(123456U, r2.value.b);
}

TEST(PulseCounter, CapturedEdgeAcrossWrap) {
  PulseCounter<NearWrapTargetSync> c;
  for (std::uint32_t i = 0U; i < 4U; ++i) {
    c.ISR_onEdgeCaptured(1000U + i);
  }
  const rwtacho::core::PairRead r = c.lastCapture();
  UNSIGNED_LONGS_EQUAL(1U, c.total());
  UNSIGNED_LONGS_EQUAL(1U, r.value.a);
  UNSIGNED_LONGS_EQUAL(1003U, r.value.b);
}

TEST(PulseCounter, IsrFunctionsNeverTakeTheCriticalSection) {
  PulseCounter<CriticalSectionSync<CountingCriticalSection>> c;
  {
    const IsrScope isr;
    c.ISR_onEdge();
    c.ISR_onEdgeCaptured(77U);
    UNSIGNED_LONGS_EQUAL(2U, c.ISR_total());
  }
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::takenInIsr);
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::entered);
  // the task side takes it once per read
  UNSIGNED_LONGS_EQUAL(2U, c.total());
  UNSIGNED_LONGS_EQUAL(1U, CountingCriticalSection::entered);
  const rwtacho::core::PairRead r = c.lastCapture();
  UNSIGNED_LONGS_EQUAL(2U, CountingCriticalSection::entered);
  UNSIGNED_LONGS_EQUAL(2U, r.value.a);
  UNSIGNED_LONGS_EQUAL(77U, r.value.b);
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::depth);
}
