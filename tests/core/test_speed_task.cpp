// SpeedTask (include/rwtacho/core/speed_task.hpp, speed_task_impl.hpp): the sampling task.
#include <CppUTest/TestHarness.h>
#include <cstdint>
#include <cstring>

#include "fakes/fake_hardware_counter.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"
#include "test_support.hpp"

using rwtacho::core::ConfigError;
using rwtacho::core::ReferenceSource;
using rwtacho::core::SpeedTask;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoModel;
using rwtacho::core::TachoTelemetry;
using rwtacho::core::TickSample;
using rwtacho::fx::RpmQ16;
using rwtacho::testing::Rng;
namespace status = rwtacho::core::status;

namespace {

constexpr std::int64_t kRev = rwtacho::testing::kNdegPerRev;

/// The paper's Table 1 wheel: P = 18, Ts = 0.1 s, with a window of 4 and no acceleration.
TachoConfig table1Config(std::uint16_t window = 4U) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.windowSamples = window;
  c.maxAccelRpmPerSec = 0U;
  c.persistSamples = 1U;
  c.clearSamples = 1U;
  return c;
}

/// Drives a task the way the tick ISR would: a wrapping counter of `width` bits and a tick
/// sequence, with the test choosing how many pulses and periods each sample holds.
struct Rig {
  SpeedTask<> task;
  rwtacho::fakes::FakeHardwarePulseCounter counter;
  std::uint32_t seq;

  explicit Rig(const TachoConfig& c, std::uint32_t startSeq = 1000U, std::uint32_t startCount = 0U,
               std::uint32_t garbage = 0U)
      : counter(c.counterWidthBits, startCount, garbage), seq(startSeq) {
    LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
    const TachoTelemetry& t = task.step(TickSample{seq, counter.read(), true});
    CHECK_TRUE((t.status & status::kResync) != 0U);
  }
  const TachoTelemetry& tick(std::uint64_t pulses, std::uint32_t periods = 1U) {
    counter.advance(pulses);
    seq += periods;
    return task.step(TickSample{seq, counter.read(), true});
  }
  const TachoTelemetry& telemetry() const { return task.telemetry(); }
  const TachoTelemetry& repeat() { return task.step(TickSample{seq, counter.read(), true}); }
  const TachoTelemetry& torn(std::uint64_t pulses, std::uint32_t periods = 1U) {
    counter.advance(pulses);
    seq += periods;
    return task.step(TickSample{seq, counter.read() ^ 0x5A5AU, false});
  }
};

bool has(const TachoTelemetry& t, std::uint32_t bit) { return (t.status & bit) != 0U; }

// Speed of `count` pulses over `periods` periods from first principles: 60 count / (P Ts) rpm,
// in Q16, rounded down (exact rational arithmetic: P and Ts are integers here).
std::int32_t speedQ16(std::uint64_t count, std::uint64_t periods, std::uint64_t pulses, std::uint64_t tsUs) {
  return static_cast<std::int32_t>((count * 60'000'000ULL * 65536ULL) / (periods * pulses * tsUs));
}

}  // namespace

TEST_GROUP(SpeedTask){};

// ---- configuration ----------------------------------------------------------------------------

TEST(SpeedTask, ReportsNotConfiguredUntilConfigureSucceeds) {
  SpeedTask<> task;
  CHECK_TRUE(has(task.step(TickSample{1U, 0U, true}), status::kNotConfigured));
  TachoConfig bad = rwtacho::core::defaultConfig();
  bad.pulsesPerRev = 0U;
  CHECK_TRUE(task.configure(bad) != ConfigError::Ok);
  CHECK_TRUE(has(task.step(TickSample{2U, 5U, true}), status::kNotConfigured));
  CHECK_TRUE(task.configure(rwtacho::core::defaultConfig()) == ConfigError::Ok);
  const TachoTelemetry& t = task.step(TickSample{3U, 5U, true});
  CHECK_FALSE(has(t, status::kNotConfigured));
  CHECK_TRUE(has(t, status::kResync));
}

TEST(SpeedTask, DefaultConfigIsThePapersWheelAndValid) {
  const TachoConfig c = rwtacho::core::defaultConfig();
  UNSIGNED_LONGS_EQUAL(18U, c.pulsesPerRev);
  UNSIGNED_LONGS_EQUAL(100'000U, c.samplePeriodUs);
  UNSIGNED_LONGS_EQUAL(1000U, c.thetaEMilliDeg);
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::Ok);
}

TEST(SpeedTask, EveryConfigErrorIsReported) {
  struct Case {
    void (*mutate)(TachoConfig&);
    ConfigError expected;
  };
  const Case cases[] = {
      {[](TachoConfig& c) { c.pulsesPerRev = 0U; }, ConfigError::PulsesPerRevOutOfRange},
      {[](TachoConfig& c) { c.pulsesPerRev = 257U; }, ConfigError::PulsesPerRevOutOfRange},
      {[](TachoConfig& c) { c.samplePeriodUs = 999U; }, ConfigError::SamplePeriodOutOfRange},
      {[](TachoConfig& c) { c.samplePeriodUs = 2'000'001U; }, ConfigError::SamplePeriodOutOfRange},
      {[](TachoConfig& c) { c.windowSamples = 0U; }, ConfigError::WindowOutOfRange},
      {[](TachoConfig& c) { c.windowSamples = rwtacho::core::cfg::kMaxWindow + 1U; }, ConfigError::WindowOutOfRange},
      {[](TachoConfig& c) { c.counterWidthBits = 7U; }, ConfigError::CounterWidthOutOfRange},
      {[](TachoConfig& c) { c.counterWidthBits = 33U; }, ConfigError::CounterWidthOutOfRange},
      // 8 bits hold 255 pulses; 10000 rpm at P 18, Ts 0.1 s is 300 per period
      {[](TachoConfig& c) {
         c.counterWidthBits = 8U;
         c.maxRpm = 10'000U;
       },
       ConfigError::CounterTooNarrow},
      {[](TachoConfig& c) { c.thetaEMilliDeg = 20'000U; }, ConfigError::ThetaEOutOfRange},  // = 360/P
      {[](TachoConfig& c) { c.maxRpm = 0U; }, ConfigError::MaxRpmOutOfRange},
      {[](TachoConfig& c) { c.maxRpm = 32'768U; }, ConfigError::MaxRpmOutOfRange},
      {[](TachoConfig& c) { c.maxAccelRpmPerSec = 100'001U; }, ConfigError::AccelOutOfRange},
      {[](TachoConfig& c) { c.persistSamples = 0U; }, ConfigError::PersistenceOutOfRange},
      {[](TachoConfig& c) { c.clearSamples = 0U; }, ConfigError::PersistenceOutOfRange},
      {[](TachoConfig& c) { c.tickTimingUs = 50'001U; }, ConfigError::TickTimingOutOfRange},
      {[](TachoConfig& c) {
         c.pulsesPerRev = 1U;
         c.samplePeriodUs = 1'000U;
       },
       ConfigError::CountSpeedOutOfRange},
      {[](TachoConfig& c) { c.tachoModel = static_cast<TachoModel>(2); }, ConfigError::TachoModelOutOfRange},
      {[](TachoConfig& c) { c.referenceSource = static_cast<ReferenceSource>(9); },
       ConfigError::ReferenceSourceOutOfRange},
      {[](TachoConfig& c) { c.estimator = static_cast<rwtacho::core::EstimatorKind>(4); },
       ConfigError::EstimatorOutOfRange},
  };
  bool seen[32] = {};
  // valid configurations this platform cannot run (SpeedTaskCapture tests them one by one)
  seen[static_cast<int>(ConfigError::NoCaptureTimer)] = true;
  seen[static_cast<int>(ConfigError::CaptureTimerOutOfRange)] = true;
  seen[static_cast<int>(ConfigError::CaptureThetaEOutOfRange)] = true;
  for (const Case& k : cases) {
    TachoConfig c = rwtacho::core::defaultConfig();
    k.mutate(c);
    LONGS_EQUAL(static_cast<int>(k.expected), static_cast<int>(rwtacho::core::validate(c)));
    SpeedTask<> task;
    LONGS_EQUAL(static_cast<int>(k.expected), static_cast<int>(task.configure(c)));
    CHECK_TRUE(has(task.telemetry(), status::kNotConfigured));
    seen[static_cast<int>(k.expected)] = true;
  }
  // every enumerator other than Ok was produced, and each has its own name
  for (int e = 1; e <= static_cast<int>(rwtacho::core::kLastConfigError); ++e) {
    CHECK_TRUE(seen[e]);
    for (int f = 0; f < e; ++f) {
      CHECK_TRUE(std::strcmp(rwtacho::core::configErrorName(static_cast<ConfigError>(e)),
                             rwtacho::core::configErrorName(static_cast<ConfigError>(f))) != 0);
    }
  }
}

TEST(SpeedTask, ConfigLimitsAreInclusive) {
  const auto ok = [](void (*m)(TachoConfig&)) {
    TachoConfig c = rwtacho::core::defaultConfig();
    m(c);
    return rwtacho::core::validate(c) == ConfigError::Ok;
  };
  CHECK_TRUE(ok([](TachoConfig& c) {
    c.pulsesPerRev = 1U;
    c.thetaEMilliDeg = 0U;
  }));
  CHECK_TRUE(ok([](TachoConfig& c) {
    c.pulsesPerRev = 256U;
    c.thetaEMilliDeg = 0U;
  }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.samplePeriodUs = 1'000U; }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.samplePeriodUs = 2'000'000U; }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.windowSamples = 1U; }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.windowSamples = rwtacho::core::cfg::kMaxWindow; }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.maxRpm = 32'767U; }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.maxAccelRpmPerSec = 100'000U; }));
  CHECK_TRUE(ok([](TachoConfig& c) { c.thetaEMilliDeg = 19'999U; }));  // just below 360/P
  CHECK_TRUE(ok([](TachoConfig& c) {
    c.tachoModel = TachoModel::Ideal;
    c.thetaEMilliDeg = 90'000U;
  }));
  // 8 bits: 255 >= ceil(8000 * 18 * 0.1 / 60) + 2 = 242
  CHECK_TRUE(ok([](TachoConfig& c) {
    c.counterWidthBits = 8U;
    c.maxRpm = 8'000U;
  }));
}

// ---- counting, speeds, sample index -----------------------------------------------------------

TEST(SpeedTask, FirstTickPrimesWithoutACount) {
  SpeedTask<> task;
  (void)task.configure(table1Config());
  const TachoTelemetry& t = task.step(TickSample{77U, 1234U, true});
  CHECK_TRUE(has(t, status::kResync));
  CHECK_FALSE(has(t, status::kCountValid));
  UNSIGNED_LONGS_EQUAL(77U, t.sampleIndex);
}

TEST(SpeedTask, CountIsTheDifferenceOfLatchedCounterAndSampleIndexIsTheTick) {
  Rig rig(table1Config());
  for (std::uint32_t i = 1U; i <= 10U; ++i) {
    const TachoTelemetry& t = rig.tick(i);
    CHECK_TRUE(has(t, status::kCountValid));
    UNSIGNED_LONGS_EQUAL(i, t.count);
    UNSIGNED_LONGS_EQUAL(1U, t.periods);
    UNSIGNED_LONGS_EQUAL(rig.seq, t.sampleIndex);
  }
}

TEST(SpeedTask, TelemetrySpeedIsOneCountSpeedTimesCount) {
  // w_M = 60 mcnt / (P Ts): one count is 33.33 rpm (Table 1), 3 counts 100 rpm.
  Rig rig(table1Config());
  LONGS_EQUAL(2'184'533, rig.tick(1U).speedRpmQ16);  // 33.3333 rpm, floor
  LONGS_EQUAL(100 * 65536, rig.tick(3U).speedRpmQ16);
  LONGS_EQUAL(0, rig.tick(0U).speedRpmQ16);
}

TEST(SpeedTask, Table2FiftyRpmAverageIsExact) {
  // 50 rpm at P = 18, Ts = 0.1 s counts 1,2,1,2 (Table 2); an even window resolves it exactly.
  Rig rig(table1Config(4U));
  std::int64_t counts[40];
  rwtacho::model::forwardCounts(rwtacho::model::PulseGeometry::ideal(18), 0.0, 50.0, 0.1, counts, 40U);
  for (std::int64_t c : counts) {
    (void)rig.tick(static_cast<std::uint64_t>(c));
  }
  const TachoTelemetry& t = rig.telemetry();
  CHECK_TRUE(has(t, status::kWindowFull));
  UNSIGNED_LONGS_EQUAL(4U, t.windowFill);
  LONGS_EQUAL(50 * 65536, t.avgSpeedRpmQ16);
  UNSIGNED_LONGS_EQUAL(3U * 65536U / 2U, t.avgCountQ16);  // 1.5 counts per period
  CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh));
}

TEST(SpeedTask, TickSequenceWrapsAt2Pow32) {
  Rig rig(table1Config(), 0xFFFFFFFEU);
  const TachoTelemetry& a = rig.tick(2U);
  UNSIGNED_LONGS_EQUAL(0xFFFFFFFFU, a.sampleIndex);
  const TachoTelemetry& b = rig.tick(3U);
  UNSIGNED_LONGS_EQUAL(0U, b.sampleIndex);
  UNSIGNED_LONGS_EQUAL(3U, b.count);
  UNSIGNED_LONGS_EQUAL(1U, b.periods);
  CHECK_FALSE(has(b, status::kOverrun));
}

TEST(SpeedTask, ThirtyTwoBitCounterWraps) {
  Rig rig(table1Config(), 5U, 0xFFFFFFF0U);
  const TachoTelemetry& t = rig.tick(40U);
  UNSIGNED_LONGS_EQUAL(40U, t.count);
}

TEST(SpeedTask, EightBitCounterWraps) {
  TachoConfig c = table1Config();
  c.counterWidthBits = 8U;
  c.maxRpm = 8'000U;                  // at most 242 pulses per period: fits 8 bits
  Rig rig(c, 1U, 200U, 0xABCDEF00U);  // the register's bits above 8 are junk
  for (int i = 0; i < 50; ++i) {
    const TachoTelemetry& t = rig.tick(240U);  // wraps almost every sample
    UNSIGNED_LONGS_EQUAL(240U, t.count);
    CHECK_FALSE(has(t, status::kImplausibleCount));
  }
}

TEST(SpeedTask, SixteenBitCounterWraps) {
  TachoConfig c = table1Config();
  c.counterWidthBits = 16U;
  c.pulsesPerRev = 256U;
  c.samplePeriodUs = 1'000'000U;
  c.maxRpm = 15'000U;  // 64000 + 2 pulses per period: just fits 16 bits
  c.thetaEMilliDeg = 100U;
  Rig rig(c, 1U, 60'000U, 0xFFFF0000U);
  for (int i = 0; i < 20; ++i) {
    const TachoTelemetry& t = rig.tick(63'999U);
    UNSIGNED_LONGS_EQUAL(63'999U, t.count);
  }
  UNSIGNED_LONGS_EQUAL(1U, rig.task.derived().maxPeriodsPerSample);  // a second period could alias
}

// ---- faults are data ----------------------------------------------------------------------------

TEST(SpeedTask, OverrunIsATickSequenceJump) {
  Rig rig(table1Config());
  (void)rig.tick(3U);
  const TachoTelemetry& t = rig.tick(9U, 3U);  // the task missed two ticks
  CHECK_TRUE(has(t, status::kOverrun));
  CHECK_TRUE(has(t, status::kCountValid));
  UNSIGNED_LONGS_EQUAL(3U, t.periods);
  UNSIGNED_LONGS_EQUAL(9U, t.count);
  UNSIGNED_LONGS_EQUAL(2U, t.overrunTicks);
  LONGS_EQUAL(speedQ16(9U, 3U, 18U, 100'000U), t.speedRpmQ16);  // 100 rpm: 9 pulses over 0.3 s
  LONGS_EQUAL(100 * 65536, t.speedRpmQ16);
  const TachoTelemetry& u = rig.tick(3U, 2U);
  UNSIGNED_LONGS_EQUAL(3U, u.overrunTicks);
}

TEST(SpeedTask, DuplicateTickAddsNothing) {
  Rig rig(table1Config());
  (void)rig.tick(3U);
  (void)rig.tick(3U);
  const std::uint16_t fill = rig.task.telemetry().windowFill;
  const TachoTelemetry& t = rig.repeat();
  CHECK_TRUE(has(t, status::kDuplicateTick));
  CHECK_FALSE(has(t, status::kCountValid));
  UNSIGNED_LONGS_EQUAL(1U, t.duplicateTicks);
  UNSIGNED_LONGS_EQUAL(fill, t.windowFill);
  const TachoTelemetry& n = rig.tick(3U);  // the next real tick is a plain one-period sample
  UNSIGNED_LONGS_EQUAL(3U, n.count);
  UNSIGNED_LONGS_EQUAL(1U, n.periods);
  UNSIGNED_LONGS_EQUAL(fill + 1U, n.windowFill);
}

TEST(SpeedTask, TornSnapshotIsFlaggedAndTheNextTickCoversTheGap) {
  Rig rig(table1Config());
  (void)rig.tick(3U);
  const TachoTelemetry& t = rig.torn(4U);
  CHECK_TRUE(has(t, status::kTornSnapshot));
  CHECK_FALSE(has(t, status::kCountValid));
  UNSIGNED_LONGS_EQUAL(1U, t.tornSnapshots);
  const TachoTelemetry& n = rig.tick(5U);
  UNSIGNED_LONGS_EQUAL(9U, n.count);  // no pulse lost: 4 + 5 over two periods
  UNSIGNED_LONGS_EQUAL(2U, n.periods);
}

TEST(SpeedTask, FaultLatchSurvivesTornAndDuplicateSteps) {
  Rig rig(table1Config(1U));
  (void)rig.tick(3U);
  CHECK_TRUE(has(rig.tick(30U), status::kFaultLatched));
  CHECK_TRUE(has(rig.repeat(), status::kFaultLatched));
  CHECK_TRUE(has(rig.torn(3U), status::kFaultLatched));
}

TEST(SpeedTask, ResyncAfterLongGap) {
  Rig rig(table1Config(4U));
  for (int i = 0; i < 6; ++i) {
    (void)rig.tick(3U);
  }
  CHECK_TRUE(has(rig.telemetry(), status::kWindowFull));
  const std::uint32_t gap = rig.task.derived().maxPeriodsPerSample + 1U;
  const TachoTelemetry& t = rig.tick(3U * gap, gap);
  CHECK_TRUE(has(t, status::kResync));
  CHECK_TRUE(has(t, status::kOverrun));
  CHECK_FALSE(has(t, status::kCountValid));  // the counter may have wrapped: not a sample
  CHECK_FALSE(has(t, status::kBandChecked));
  UNSIGNED_LONGS_EQUAL(0U, t.windowFill);
  // the last good average is kept, marked not valid (item 8 of issue 8: it read 0 before)
  CHECK_FALSE(has(t, status::kAvgValid));
  LONGS_EQUAL(100 * 65536, t.avgSpeedRpmQ16);
  UNSIGNED_LONGS_EQUAL(3U * 65536U, t.avgCountQ16);
  CHECK_TRUE(has(t, status::kHoldingReference));
  // while the window refills, the monitor checks against the held window, aged by the gap
  for (int i = 0; i < 3; ++i) {
    const TachoTelemetry& r = rig.tick(3U);
    CHECK_TRUE(has(r, status::kRefValid) && has(r, status::kBandChecked));
    CHECK_TRUE(has(r, status::kHoldingReference));
    CHECK_FALSE(has(r, status::kAvgValid));
  }
  const TachoTelemetry& f = rig.tick(3U);
  CHECK_TRUE(has(f, status::kWindowFull) && has(f, status::kAvgValid));
  CHECK_FALSE(has(f, status::kHoldingReference));
  const TachoTelemetry& c = rig.tick(3U);
  CHECK_TRUE(has(c, status::kBandChecked));
  LONGS_EQUAL(100 * 65536, c.avgSpeedRpmQ16);
}

TEST(SpeedTask, NarrowCounterGapThatCouldAliasResyncs) {
  TachoConfig c = table1Config();
  c.counterWidthBits = 8U;
  c.maxRpm = 8'000U;  // 242 per period: two periods could wrap 8 bits
  Rig rig(c);
  UNSIGNED_LONGS_EQUAL(1U, rig.task.derived().maxPeriodsPerSample);
  (void)rig.tick(10U);
  CHECK_TRUE(has(rig.tick(20U, 2U), status::kResync));
}

TEST(SpeedTask, ImplausibleCountIsFlaggedAndNotAveraged) {
  Rig rig(table1Config(4U));
  for (int i = 0; i < 5; ++i) {
    (void)rig.tick(3U);
  }
  const std::uint32_t limit = rig.task.derived().maxCountsPerPeriod;
  // 6000 rpm at P 18 over Ts + tickTimingUs = 0.10005 s is 180.09 pulses, ceil + 2 for the band
  UNSIGNED_LONGS_EQUAL(183U, limit);
  const TachoTelemetry& t = rig.tick(limit + 1U);
  CHECK_TRUE(has(t, status::kImplausibleCount));
  CHECK_TRUE(has(t, status::kBandHigh));
  UNSIGNED_LONGS_EQUAL(1U, t.implausibleCounts);
  // not averaged: the window restarts (a window with a hole would understate its error, see
  // HealthyWheelAfterSpuriousBurstIsNotFlagged), so nothing of the burst reaches the average
  CHECK_TRUE(has(t, status::kResync));
  CHECK_TRUE(has(t, status::kNotTrustworthy));
  UNSIGNED_LONGS_EQUAL(0U, t.windowFill);
  // the average keeps its last good value, marked not valid (it read 0 before issue 8)
  CHECK_FALSE(has(t, status::kAvgValid));
  UNSIGNED_LONGS_EQUAL(3U * 65536U, t.avgCountQ16);
  LONGS_EQUAL(100 * 65536, t.avgSpeedRpmQ16);
  const TachoTelemetry& n = rig.tick(3U);
  UNSIGNED_LONGS_EQUAL(1U, n.windowFill);
  LONGS_EQUAL(100 * 65536, n.avgSpeedRpmQ16);
  CHECK_FALSE(has(rig.tick(limit, 1U), status::kImplausibleCount));  // the limit itself is plausible
}

TEST(SpeedTask, HealthyWheelAfterSpuriousBurstIsNotFlagged) {
  // A burst of spurious pulses in one sample is implausible and flagged; the healthy samples
  // after it must not be (the average must not be left claiming more than it knows).
  Rng rng(0x5B0257U);
  std::uint32_t afterBurstChecked = 0U;
  for (int w = 0; w < 300; ++w) {
    TachoConfig c = table1Config(static_cast<std::uint16_t>(rng.uniform(1U, 40U)));
    c.maxRpm = 6'000U;
    c.maxAccelRpmPerSec = static_cast<std::uint32_t>(rng.uniform(0U, 3'000U));
    std::int64_t offsets[18];
    rwtacho::testing::randomOffsets(rng, 18U, 1000U, offsets);
    const std::int64_t maxRate = rwtacho::testing::ndegPerPeriod(5'000U, c.samplePeriodUs);
    rwtacho::testing::Wheel wheel(18U, offsets, rng.uniformSigned(0, kRev - 1), rng.uniformSigned(0, maxRate));
    const std::int64_t accelMax = rwtacho::testing::ndegPerPeriodSq(c.maxAccelRpmPerSec, c.samplePeriodUs);
    Rig rig(c);
    const std::uint32_t burstAt = c.windowSamples + static_cast<std::uint32_t>(rng.uniform(1U, 10U));
    std::int64_t accel = rng.chance(50U) ? accelMax : -accelMax;
    for (std::uint32_t n = 0U; n < burstAt + 3U * c.windowSamples + 5U; ++n) {
      const std::int64_t cnt = wheel.turn(wheel.clampAccel(accel, maxRate));
      accel = rng.chance(5U) ? -accel : accel;
      const std::uint64_t spurious = (n == burstAt) ? 1'000U : 0U;
      const TachoTelemetry& t = rig.tick(static_cast<std::uint64_t>(cnt) + spurious);
      if (n == burstAt) {
        CHECK_TRUE(has(t, status::kImplausibleCount));
      } else if (n > burstAt) {
        afterBurstChecked += has(t, status::kBandChecked) ? 1U : 0U;
        CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh));
      }
    }
  }
  CHECK_TRUE(afterBurstChecked > 1000U);
}

TEST(SpeedTask, MissingPulsesLatchAFaultAfterPersistence) {
  TachoConfig c = table1Config(4U);
  c.persistSamples = 3U;
  c.clearSamples = 2U;
  Rig rig(c);
  for (int i = 0; i < 6; ++i) {
    (void)rig.tick(30U);  // 1000 rpm
  }
  CHECK_FALSE(has(rig.tick(20U), status::kFaultLatched));  // a third of the pulses lost
  CHECK_TRUE(has(rig.telemetry(), status::kBandLow));
  (void)rig.tick(20U);
  const TachoTelemetry& t = rig.tick(20U);
  CHECK_TRUE(has(t, status::kFaultLatched));
  UNSIGNED_LONGS_EQUAL(3U, t.violationsLow);
  UNSIGNED_LONGS_EQUAL(3U, t.consecutiveViolations);
  UNSIGNED_LONGS_EQUAL(3U, t.maxConsecutiveViolations);
}

TEST(SpeedTask, SpeedBeyondQ16RangeIsFlaggedSaturated) {
  TachoConfig c = table1Config(1U);
  c.pulsesPerRev = 1U;
  c.samplePeriodUs = 2'000U;  // one count in 2 ms at P = 1 is 30000 rpm, two are beyond Q15.16
  c.thetaEMilliDeg = 0U;
  c.maxRpm = 32'767U;
  c.tickTimingUs = 0U;
  Rig rig(c);
  LONGS_EQUAL(30'000 * 65536, rig.tick(1U).speedRpmQ16);
  const TachoTelemetry& t = rig.tick(2U);
  CHECK_TRUE(has(t, status::kSpeedSaturated));
  LONGS_EQUAL(INT32_MAX, t.speedRpmQ16);
}

// ---- reference sources and status bits -----------------------------------------------------------

TEST(SpeedTask, OwnAverageStatusBitsFollowTheWindow) {
  Rig rig(table1Config(3U));
  const TachoTelemetry& a = rig.tick(3U);
  CHECK_TRUE(has(a, status::kCountValid));
  CHECK_FALSE(has(a, status::kRefValid) || has(a, status::kBandChecked) || has(a, status::kWindowFull));
  CHECK_FALSE(has(a, status::kExternalRef));
  (void)rig.tick(3U);
  const TachoTelemetry& c = rig.tick(3U);
  CHECK_TRUE(has(c, status::kWindowFull));
  CHECK_FALSE(has(c, status::kRefValid));  // checked against the previous samples only
  const TachoTelemetry& d = rig.tick(3U);
  CHECK_TRUE(has(d, status::kRefValid) && has(d, status::kBandChecked));
  UNSIGNED_LONGS_EQUAL(3U * 65536U, d.refCountQ16);
  CHECK_TRUE(d.bandLo <= 3U && d.bandHi >= 3U);
}

TEST(SpeedTask, ExternalReferenceMode) {
  TachoConfig c = table1Config(4U);
  c.referenceSource = ReferenceSource::External;
  Rig rig(c);
  const TachoTelemetry& a = rig.tick(30U);
  CHECK_TRUE(has(a, status::kExternalRef));
  CHECK_FALSE(has(a, status::kBandChecked));  // no reference set yet
  // commanded 1000 rpm (30 pulses per period) within 10 rpm; the sign of the command is ignored
  rig.task.setExternalReference(RpmQ16::fromInt(-1000), RpmQ16::fromInt(10));
  const TachoTelemetry& b = rig.tick(30U);  // checked at once: no window to fill in this mode
  CHECK_TRUE(has(b, status::kBandChecked) && has(b, status::kRefValid));
  CHECK_FALSE(has(b, status::kBandLow) || has(b, status::kBandHigh));
  UNSIGNED_LONGS_EQUAL(30U * 65536U, b.refCountQ16);
  // 1010 rpm is 30.3 counts, + e 0.1: at most 31; 1000 rpm - 10: 29.7 - 0.1 -> at least 29
  UNSIGNED_LONGS_EQUAL(29U, b.bandLo);
  UNSIGNED_LONGS_EQUAL(31U, b.bandHi);
  CHECK_TRUE(has(rig.tick(32U), status::kBandHigh));
  CHECK_TRUE(has(rig.tick(28U), status::kBandLow));
  rig.task.clearExternalReference();
  CHECK_FALSE(has(rig.tick(30U), status::kBandChecked));
}

TEST(SpeedTask, ExternalReferenceSurvivesReconfiguration) {
  // The reference is a speed; reconfiguring P or Ts must re-express it in counts.
  TachoConfig c = table1Config(4U);
  c.referenceSource = ReferenceSource::External;
  Rig rig(c);
  rig.task.setExternalReference(RpmQ16::fromInt(1000), RpmQ16::fromInt(10));
  c.pulsesPerRev = 36U;
  c.thetaEMilliDeg = 500U;
  CHECK_TRUE(rig.task.configure(c) == ConfigError::Ok);
  (void)rig.task.step(TickSample{rig.seq, rig.counter.read(), true});  // primes again
  const TachoTelemetry& t = rig.tick(60U);                             // 1000 rpm at P 36, Ts 0.1 s
  CHECK_TRUE(has(t, status::kBandChecked));
  CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh));
  UNSIGNED_LONGS_EQUAL(60U * 65536U, t.refCountQ16);
}

TEST(SpeedTask, IdealTachoModelHasNoMisplacementAllowance) {
  TachoConfig c = table1Config(4U);
  c.tachoModel = TachoModel::Ideal;
  c.thetaEMilliDeg = 5'000U;  // ignored in ideal mode
  Rig rig(c);
  UNSIGNED_LONGS_EQUAL(0U, rig.task.derived().eQ16);
  c.tachoModel = TachoModel::Nonuniform;
  Rig rig2(c);
  CHECK_TRUE(rig2.task.derived().eQ16 > 0U);
}

// ---- property: a healthy wheel through the whole task ----------------------------------------------

TEST(SpeedTask, HealthyWheelsThroughTheTaskAreNeverFlaggedAndAverageIsWithinBound) {
  // Random healthy wheels through the whole task, with overruns, torn reads, duplicate ticks,
  // long gaps and 8/16/32-bit counters: never a band flag, and the average speed is within its
  // bound (1 + e)/p counts per period of the true mean speed over the window (+ 1 LSB).
  Rng rng(0x7A5C0001U);
  std::uint32_t checked = 0U;
  std::uint32_t averaged = 0U;
  for (int w = 0; w < 2000; ++w) {
    TachoConfig c = rwtacho::core::defaultConfig();
    c.pulsesPerRev = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    c.samplePeriodUs = static_cast<std::uint32_t>(rng.uniform(10'000U, 1'000'000U));
    c.windowSamples = static_cast<std::uint16_t>(rng.uniform(1U, 64U));
    c.thetaEMilliDeg = static_cast<std::uint32_t>(rng.uniform(0U, 180'000U / c.pulsesPerRev));
    c.maxRpm = 10'000U;
    c.maxAccelRpmPerSec = static_cast<std::uint32_t>(rng.uniform(0U, 2'000U));
    c.persistSamples = 1U;
    const std::uint8_t widths[3] = {8U, 16U, 32U};
    c.counterWidthBits = widths[rng.uniform(0U, 2U)];
    if (rwtacho::core::validate(c) == ConfigError::CounterTooNarrow) {
      c.counterWidthBits = 32U;
    }
    std::int64_t offsets[64];
    rwtacho::testing::randomOffsets(rng, c.pulsesPerRev, c.thetaEMilliDeg, offsets);
    const std::int64_t maxRate = rwtacho::testing::ndegPerPeriod(c.maxRpm, c.samplePeriodUs);
    rwtacho::testing::Wheel wheel(c.pulsesPerRev, offsets, rng.uniformSigned(0, kRev - 1),
                                  rng.uniformSigned(0, maxRate));
    const std::int64_t accelMax = rwtacho::testing::ndegPerPeriodSq(c.maxAccelRpmPerSec, c.samplePeriodUs);
    Rig rig(c, static_cast<std::uint32_t>(rng.next()), static_cast<std::uint32_t>(rng.next()));
    const double e = static_cast<double>(rig.task.derived().eQ16) / 65536.0;
    const double oneCountRpm = 60.0 / (c.pulsesPerRev * (c.samplePeriodUs * 1e-6));
    // per averaged sample: the angle at its end and the periods it spans
    static std::int64_t phiAfter[512];
    static std::uint32_t periodsOf[512];
    std::uint32_t entries = 0U;
    phiAfter[0] = wheel.phi();
    std::int64_t accel = 0;
    const auto turn = [&](std::uint32_t periods) {
      std::int64_t cnt = 0;
      for (std::uint32_t i = 0U; i < periods; ++i) {
        if (rng.chance(10U)) {
          accel = rng.uniformSigned(-accelMax, accelMax);
        }
        cnt += wheel.turn(wheel.clampAccel(accel, maxRate));
      }
      return static_cast<std::uint64_t>(cnt);
    };
    for (std::uint32_t n = 0U; n < c.windowSamples + 60U; ++n) {
      std::uint32_t span = rng.chance(5U) ? static_cast<std::uint32_t>(rng.uniform(2U, 20U)) : 1U;
      if (rng.chance(3U)) {
        // the tick at the end of `span` periods is read torn; one period later a good read
        (void)rig.torn(turn(span), span);
        CHECK_TRUE(has(rig.task.telemetry(), status::kTornSnapshot));
        span += 1U;
        (void)rig.tick(turn(1U), 1U);
      } else {
        (void)rig.tick(turn(span), span);
      }
      const TachoTelemetry tel = rig.task.telemetry();  // copy: a duplicate step overwrites it
      if (rng.chance(3U)) {
        const TachoTelemetry& dup = rig.repeat();
        CHECK_TRUE(has(dup, status::kDuplicateTick));
        UNSIGNED_LONGS_EQUAL(tel.windowFill, dup.windowFill);
        LONGS_EQUAL(tel.avgSpeedRpmQ16, dup.avgSpeedRpmQ16);
      }
      CHECK_FALSE(has(tel, status::kBandLow) || has(tel, status::kBandHigh) || has(tel, status::kFaultLatched));
      CHECK_FALSE(has(tel, status::kImplausibleCount));
      checked += has(tel, status::kBandChecked) ? 1U : 0U;
      if (has(tel, status::kResync)) {
        CHECK_TRUE(span > rig.task.derived().maxPeriodsPerSample);
        entries = 0U;
        phiAfter[0] = wheel.phi();
        continue;
      }
      UNSIGNED_LONGS_EQUAL(span, tel.periods);
      ++entries;
      phiAfter[entries] = wheel.phi();
      periodsOf[entries] = span;
      const std::uint32_t fill = tel.windowFill;
      std::uint32_t p = 0U;
      for (std::uint32_t i = entries - fill + 1U; i <= entries; ++i) {
        p += periodsOf[i];
      }
      const double dPhiDeg = static_cast<double>(wheel.phi() - phiAfter[entries - fill]) / 1e9;
      const double trueRpm = dPhiDeg / 6.0 / (p * (c.samplePeriodUs * 1e-6));
      const double avgRpm = static_cast<double>(tel.avgSpeedRpmQ16) / 65536.0;
      const double bound = (1.0 + e) / p * oneCountRpm + 1.0 / 65536.0;
      CHECK_TRUE(avgRpm - trueRpm < bound);
      CHECK_TRUE(trueRpm - avgRpm < bound);
      ++averaged;
    }
  }
  CHECK_TRUE(checked > 40'000U);
  CHECK_TRUE(averaged > 100'000U);
}
