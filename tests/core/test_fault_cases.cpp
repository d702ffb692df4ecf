// The independent review's fault cases (issue 8, items 1, 7, 8) on exact edge timelines: the
// paper's wheel (P 18, Ts 0.1 s) at 1000 rpm with pulses misplaced +-1 deg alternately, a fault
// from sample 41. The monitor must not learn a fault: a flagged count never enters the estimator
// that builds its reference, the reference ages at maxAccel while counts are flagged, and the
// latch clears only after clearSamples good counts against that clean reference or by command.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "edge_timeline.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "tacho_drive.hpp"
#include "target_sync.hpp"

using rwtacho::core::ConfigError;
using rwtacho::core::ReferenceSource;
using rwtacho::core::SpeedTask;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoTelemetry;
using rwtacho::fx::RpmQ16;
using rwtacho::testing::EdgeTimeline;
using rwtacho::testing::Fault;
using rwtacho::testing::flaggedBand;
using rwtacho::testing::hasBit;
using rwtacho::testing::TachoDrive;
namespace status = rwtacho::core::status;

namespace {

constexpr std::uint32_t kFaultFrom = 41U;

struct Case {
  SpeedTask<> task;
  std::int64_t offsets[18];
  EdgeTimeline wheel;
  TachoDrive drive;
  explicit Case(const TachoConfig& c, std::int64_t rpm = 1000)
      : wheel((rwtacho::testing::alternatingOffsets(18U, 1'000'000'000, offsets), 18U), offsets, 0,
              EdgeTimeline::rateOfRpm(rpm)),
        drive(task, wheel, c.samplePeriodUs) {
    LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
    (void)drive.tick();  // primes
  }
  /// Sample n (1-based) with the fault active from kFaultFrom on.
  const TachoTelemetry& sample(std::uint32_t n, Fault f) {
    drive.fault = n >= kFaultFrom ? f : Fault::None;
    return drive.tick();
  }
};

/// Where the latch first clears after the fault began (0 if never within `samples`).
struct Run {
  std::uint32_t firstFlagged = 0U;
  std::uint32_t lastFlagged = 0U;
  std::uint32_t latchedAt = 0U;
  std::uint32_t clearedAt = 0U;
  std::uint32_t unflaggedWhileLatched = 0U;
  std::uint32_t latchedWithoutNotTrustworthy = 0U;
  std::int32_t lastAvgRpmQ16 = 0;
};

Run runFault(Case& k, Fault f, std::uint32_t samples) {
  Run r;
  for (std::uint32_t n = 1U; n <= samples; ++n) {
    const TachoTelemetry& t = k.sample(n, f);
    if (n < kFaultFrom) {
      CHECK_FALSE(flaggedBand(t));  // healthy before the fault
      continue;
    }
    if (flaggedBand(t)) {
      r.firstFlagged = r.firstFlagged == 0U ? n : r.firstFlagged;
      r.lastFlagged = n;
    }
    const bool latched = hasBit(t, status::kFaultLatched);
    if (latched && r.latchedAt == 0U) {
      r.latchedAt = n;
    }
    if (latched && !hasBit(t, status::kNotTrustworthy)) {
      ++r.latchedWithoutNotTrustworthy;
    }
    if (!latched && r.latchedAt != 0U && r.clearedAt == 0U) {
      r.clearedAt = n;
    }
    r.lastAvgRpmQ16 = t.avgSpeedRpmQ16;
  }
  return r;
}

}  // namespace

TEST_GROUP(FaultCases){};

// Item 1, case 1. Before issue 8: flagged 41..56, latched 43, cleared at 74, then 2000.0 rpm as
// healthy. Physics: at 100 rpm/s a wheel needs 10 s (100 samples) to double 1000 rpm; the
// held reference ages at that rate, so the doubled count stays flagged for that long.
TEST(FaultCases, DoubledEdgesStayFlaggedAsLongAsPhysicsSays) {
  Case k(rwtacho::core::defaultConfig());
  const Run r = runFault(k, Fault::DoubledEdges, 400U);
  UNSIGNED_LONGS_EQUAL(41U, r.firstFlagged);
  UNSIGNED_LONGS_EQUAL(43U, r.latchedAt);
  UNSIGNED_LONGS_EQUAL(0U, r.latchedWithoutNotTrustworthy);
  // 30 counts per period more at a = 0.3 counts/period^2, minus half a window of lag and the
  // band's own width (U + e + 1 at the start): not before sample 41 + 100 - 9.5 - 10
  CHECK_TRUE(r.lastFlagged >= 41U + 80U);
  CHECK_TRUE(r.clearedAt == 0U || r.clearedAt >= 41U + 80U + 18U);
}

// Item 1, case 2. Before: flagged 41..56, latched 43, cleared at 74, 833.3 rpm and no flag.
// With maxAccel 0 no wheel can change speed: the fault stays flagged and latched for good.
TEST(FaultCases, ThreeDeadPulsesWithoutAccelerationStayLatchedForGood) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.maxAccelRpmPerSec = 0U;
  Case k(c);
  k.wheel.kill(3U);
  k.wheel.kill(9U);
  k.wheel.kill(14U);
  const Run r = runFault(k, Fault::DeadPulses, 600U);
  UNSIGNED_LONGS_EQUAL(41U, r.firstFlagged);
  UNSIGNED_LONGS_EQUAL(43U, r.latchedAt);
  UNSIGNED_LONGS_EQUAL(0U, r.clearedAt);
  UNSIGNED_LONGS_EQUAL(600U, r.lastFlagged);
  UNSIGNED_LONGS_EQUAL(0U, r.latchedWithoutNotTrustworthy);
  // the average never learnt the faulty rate: it keeps the last clean 1000 rpm
  CHECK_TRUE(r.lastAvgRpmQ16 >= 999 * 65536 && r.lastAvgRpmQ16 <= 1001 * 65536);
}

// Item 1, case 3: 1 of 18 dead at 1000 rpm removes 1.67 counts per period, less than the default
// band's acceleration allowance (U = 2.9): with its own average the monitor cannot tell it from
// a real slow-down (docs/flight-core.md 4.5), so it is not flagged (before and after). An
// external reference catches it: the commanded 1000 +- 5 rpm puts the band at 29..31, and the
// faulty counts (28.3 on average) fall below it in most samples.
TEST(FaultCases, OneDeadPulseIsInvisibleToTheOwnAverageAndCaughtByAnExternalReference) {
  Case own(rwtacho::core::defaultConfig());
  own.wheel.kill(5U);
  const Run r = runFault(own, Fault::DeadPulses, 300U);
  UNSIGNED_LONGS_EQUAL(0U, r.firstFlagged);

  TachoConfig c = rwtacho::core::defaultConfig();
  c.referenceSource = ReferenceSource::External;
  c.persistSamples = 2U;
  Case ext(c);
  ext.task.setExternalReference(RpmQ16::fromInt(1000), RpmQ16::fromInt(5));
  ext.wheel.kill(5U);
  std::uint32_t flagged = 0U;
  std::uint32_t latched = 0U;
  for (std::uint32_t n = 1U; n <= 300U; ++n) {
    const TachoTelemetry& t = ext.sample(n, Fault::DeadPulses);
    if (n < kFaultFrom) {
      CHECK_FALSE(flaggedBand(t));
    } else {
      flagged += flaggedBand(t) ? 1U : 0U;
      latched += hasBit(t, status::kFaultLatched) ? 1U : 0U;
    }
  }
  CHECK_TRUE(flagged * 2U > 260U);  // more than half of the faulty samples
  CHECK_TRUE(latched > 0U);
}

// Item 1: the latch clears by good samples only against a clean reference, and the telemetry
// says how it was cleared. A transient fault (10 samples of doubled edges) latches; once it is
// gone, clearSamples good counts clear it (kFaultClearedBySamples).
TEST(FaultCases, TransientFaultClearsBySamplesAndSaysSo) {
  Case k(rwtacho::core::defaultConfig());
  std::uint32_t clearedAt = 0U;
  for (std::uint32_t n = 1U; n <= 120U; ++n) {
    const TachoTelemetry& t = k.sample(n, n < kFaultFrom + 10U ? Fault::DoubledEdges : Fault::None);
    if (n >= kFaultFrom + 2U && n < kFaultFrom + 10U) {
      CHECK_TRUE(hasBit(t, status::kFaultLatched));
    }
    if (n >= kFaultFrom + 10U) {
      CHECK_FALSE(flaggedBand(t));  // the held reference still knows 1000 rpm
    }
    if (clearedAt == 0U && n > kFaultFrom + 2U && !hasBit(t, status::kFaultLatched)) {
      clearedAt = n;
      CHECK_TRUE(hasBit(t, status::kFaultClearedBySamples));
      CHECK_FALSE(hasBit(t, status::kFaultClearedByCommand));
    }
  }
  UNSIGNED_LONGS_EQUAL(kFaultFrom + 10U + 18U - 1U, clearedAt);  // clearSamples = 18 good counts
  CHECK_TRUE(hasBit(k.task.telemetry(), status::kAvgValid));
}

// Item 1: the explicit clear command unlatches at once and says so; a fault still present
// latches again after persistSamples (the held reference is kept).
TEST(FaultCases, ClearCommandUnlatchesAndAPersistingFaultLatchesAgain) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.maxAccelRpmPerSec = 0U;
  Case k(c);
  for (std::uint32_t n = 1U; n <= 60U; ++n) {
    (void)k.sample(n, Fault::DoubledEdges);
  }
  CHECK_TRUE(hasBit(k.task.telemetry(), status::kFaultLatched));
  const std::uint32_t lows = k.task.telemetry().violationsHigh;
  k.task.clearFault();
  CHECK_FALSE(hasBit(k.task.telemetry(), status::kFaultLatched));
  const TachoTelemetry& a = k.sample(61U, Fault::DoubledEdges);
  CHECK_FALSE(hasBit(a, status::kFaultLatched));
  CHECK_TRUE(hasBit(a, status::kFaultClearedByCommand));
  CHECK_TRUE(hasBit(a, status::kNotTrustworthy));     // flagged, though not latched
  UNSIGNED_LONGS_EQUAL(lows + 1U, a.violationsHigh);  // history kept
  (void)k.sample(62U, Fault::DoubledEdges);
  const TachoTelemetry& b = k.sample(63U, Fault::DoubledEdges);
  CHECK_TRUE(hasBit(b, status::kFaultLatched));
  CHECK_FALSE(hasBit(b, status::kFaultClearedByCommand));
  k.task.resetFaultHistory();
  UNSIGNED_LONGS_EQUAL(0U, k.task.telemetry().violationsHigh);
  CHECK_TRUE(hasBit(k.task.telemetry(), status::kFaultLatched));  // history reset keeps the latch
}

// Item 7. Before: the first step primed on the power-on (0, 0), the first sample counted 180
// instead of 30 and entered the average, and at sample 19 the perfect wheel was flagged low.
TEST(FaultCases, StepBeforeTheFirstTickDoesNotPrime) {
  rwtacho::core::PulseCounter<rwtacho::testing::TargetSync> edges;
  rwtacho::core::TickLatch<rwtacho::testing::TargetSync> latch;
  SpeedTask<> task;
  LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(rwtacho::core::defaultConfig())));
  std::int64_t offsets[18];
  rwtacho::testing::alternatingOffsets(18U, 1'000'000'000, offsets);
  EdgeTimeline wheel(18U, offsets, 0, EdgeTimeline::rateOfRpm(1000));
  std::int64_t seen = wheel.edgesAt(0);
  const auto edgesUntil = [&](std::int64_t us) {
    const std::int64_t now = wheel.edgesAt(us);
    for (std::int64_t i = seen; i < now; ++i) {
      edges.ISR_onEdge();
    }
    seen = now;
  };
  // the edge interrupt runs from t = 0; the task steps once before the tick timer has ticked
  const TachoTelemetry& t0 = task.step(latch.read());
  CHECK_TRUE(hasBit(t0, status::kNoTickYet));
  CHECK_FALSE(hasBit(t0, status::kCountValid));
  edgesUntil(500'000);  // the tick timer starts 0.5 s later
  wheel.advance(500'000);
  seen = wheel.edgesAt(0);
  std::uint32_t flagged = 0U;
  for (std::uint32_t n = 0U; n <= 60U; ++n) {
    latch.ISR_onTick(edges.ISR_total());
    const TachoTelemetry& t = task.step(latch.read());
    if (n == 1U) {
      UNSIGNED_LONGS_EQUAL(30U, t.count);
    }
    flagged += flaggedBand(t) ? 1U : 0U;
    edgesUntil(100'000);
    wheel.advance(100'000);
    seen = wheel.edgesAt(0);
  }
  UNSIGNED_LONGS_EQUAL(0U, flagged);
}

// Item 8. Before: the spurious burst (400 pulses in one sample: 13 333 rpm) was count-valid with
// an average speed of 0 and nothing saying it was unusable.
TEST(FaultCases, SpuriousBurstIsNotTrustworthyAndKeepsTheLastGoodAverage) {
  Case k(rwtacho::core::defaultConfig());
  for (std::uint32_t n = 1U; n < kFaultFrom; ++n) {
    const TachoTelemetry& t = k.sample(n, Fault::None);
    if (n >= 18U) {
      CHECK_TRUE(hasBit(t, status::kAvgValid));
      CHECK_FALSE(hasBit(t, status::kNotTrustworthy));
    }
  }
  const std::int32_t before = k.task.telemetry().avgSpeedRpmQ16;
  k.drive.burstPulses = 370U;
  const TachoTelemetry& t = k.sample(kFaultFrom, Fault::Burst);
  UNSIGNED_LONGS_EQUAL(400U, t.count);
  CHECK_TRUE(hasBit(t, status::kImplausibleCount));
  CHECK_TRUE(hasBit(t, status::kNotTrustworthy));
  CHECK_FALSE(hasBit(t, status::kAvgValid));
  LONGS_EQUAL(before, t.avgSpeedRpmQ16);
  CHECK_TRUE(t.avgSpeedRpmQ16 > 999 * 65536);
  // healthy again: the window refills against the held reference, valid once it is full
  std::uint32_t firstValid = 0U;
  for (std::uint32_t n = kFaultFrom + 1U; n <= kFaultFrom + 30U; ++n) {
    const TachoTelemetry& h = k.sample(n, Fault::None);
    CHECK_FALSE(flaggedBand(h));
    CHECK_TRUE(hasBit(h, status::kBandChecked));
    firstValid = (firstValid == 0U && hasBit(h, status::kAvgValid)) ? n : firstValid;
  }
  UNSIGNED_LONGS_EQUAL(kFaultFrom + 18U, firstValid);
}
