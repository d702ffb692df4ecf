// BandMonitor (include/rwtacho/core/band_monitor.hpp), with the moving-average reference as the
// sampling task wires it (check against the window of the previous samples, then update).
//
// The two guarantees, as property tests over thousands of random healthy wheels whose counts come
// from the model's exact forward model (PulseGeometry::countBetween on integer nanodegrees):
//   no false alarm  : a healthy wheel (|d_k| <= theta_e, |dw/dt| <= maxAccel) is never flagged;
//   bounded miss    : a count outside the true band floor(kx-e)..ceil(kx+e) by more than
//                     ceil(2U) is always flagged (and the band never reaches further than that).
// The true band is computed here from the exact angle turned (test_support.hpp), not by the core.
#include <CppUTest/TestHarness.h>
#include <cstdint>
#include <cstdio>

#include "rwtacho/core/band_monitor.hpp"
#include "rwtacho/core/estimator.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/model/equations.hpp"
#include "test_support.hpp"

using rwtacho::core::BandMonitor;
using rwtacho::core::EstimatorConfig;
using rwtacho::core::MonitorConfig;
using rwtacho::core::MonitorVerdict;
using rwtacho::core::MovingAverageEstimator;
using rwtacho::core::Reference;
using rwtacho::testing::Rng;
using rwtacho::testing::TrueBand;
using rwtacho::testing::Wheel;

namespace {
constexpr std::int64_t kRev = rwtacho::testing::kNdegPerRev;
constexpr std::uint64_t kOne = rwtacho::fx::kOne;

struct Summary {
  std::uint32_t wheels = 0U;
  std::uint64_t samples = 0U;
  std::uint64_t checked = 0U;
  std::uint64_t falseAlarms = 0U;
  std::uint64_t countOutsideTrueBand = 0U;  // the model's own claim (model::countBand)
  std::uint64_t bandMissesTruth = 0U;       // monitor band does not contain the true band
  std::uint64_t bandTooWide = 0U;           // monitor band reaches beyond true band +- ceil(2U)
  std::uint64_t probeNotFlagged = 0U;       // a count beyond that was not flagged
  std::uint64_t samplesAtBandEdge = 0U;     // healthy counts at the monitor's lo or hi (tightness)
};

struct Scenario {
  bool ramps;
  bool overruns;
};

void runHealthyWheel(Rng& rng, const Scenario& sc, Summary& sum) {
  const auto pulses = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
  const auto tsUs = static_cast<std::uint32_t>(rng.uniform(10'000U, 1'000'000U));
  const std::uint32_t maxTheta = rng.chance(85U) ? 180'000U / pulses : 360'000U / pulses - 1U;
  const auto thetaE = static_cast<std::uint32_t>(rng.chance(10U) ? 0U : rng.uniform(0U, maxTheta));
  const auto window = static_cast<std::uint16_t>(rng.chance(20U) ? rng.uniform(1U, 4U) : rng.uniform(1U, 128U));
  const auto accelRpmPerSec = static_cast<std::uint32_t>(sc.ramps ? rng.uniform(1U, 5'000U) : 0U);
  const std::uint32_t maxRpm = 10'000U;

  // the core's derived constants for this wheel (what SpeedTask::configure passes on)
  rwtacho::core::TachoConfig cfg = rwtacho::core::defaultConfig();
  cfg.pulsesPerRev = pulses;
  cfg.samplePeriodUs = tsUs;
  cfg.windowSamples = window;
  cfg.thetaEMilliDeg = thetaE;
  cfg.maxRpm = maxRpm;
  cfg.maxAccelRpmPerSec = accelRpmPerSec;
  LONGS_EQUAL(static_cast<int>(rwtacho::core::ConfigError::Ok), static_cast<int>(rwtacho::core::validate(cfg)));
  const rwtacho::core::DerivedConstants k = rwtacho::core::derive(cfg);

  MovingAverageEstimator<128> est;
  est.configure(EstimatorConfig{window, k.eQ16, k.accelQ16, window});
  BandMonitor mon;
  mon.configure(MonitorConfig{k.eQ16, 1U, 1U, 0U, 0U});

  std::int64_t offsets[64];
  rwtacho::testing::randomOffsets(rng, pulses, thetaE, offsets);
  const std::int64_t maxRate = rwtacho::testing::ndegPerPeriod(maxRpm, tsUs);
  const std::int64_t rate0 = rng.chance(5U) ? 0 : rng.uniformSigned(0, maxRate);
  Wheel wheel(pulses, offsets, rng.uniformSigned(0, kRev - 1), rate0);
  const std::int64_t accelMax = rwtacho::testing::ndegPerPeriodSq(accelRpmPerSec, tsUs);
  // ramp profile: long stretches at +-max (a real ramp), sometimes random, sometimes coasting
  std::int64_t accel = 0;

  const std::uint32_t samples = window + static_cast<std::uint32_t>(rng.uniform(20U, 60U));
  for (std::uint32_t n = 0U; n < samples; ++n) {
    const auto periods = static_cast<std::uint16_t>(sc.overruns && rng.chance(10U) ? rng.uniform(2U, 4U) : 1U);
    const std::int64_t phiStart = wheel.phi();
    std::int64_t count = 0;
    for (std::uint16_t i = 0U; i < periods; ++i) {
      if (sc.ramps && rng.chance(10U)) {
        const std::uint64_t pick = rng.uniform(0U, 3U);
        accel = pick == 0U ? accelMax
                           : (pick == 1U ? -accelMax : (pick == 2U ? 0 : rng.uniformSigned(-accelMax, accelMax)));
      }
      count += wheel.turn(wheel.clampAccel(accel, maxRate));
    }
    const TrueBand truth = rwtacho::testing::trueBand(wheel.phi() - phiStart, pulses, k.eQ16);
    ++sum.samples;
    if (count < truth.lo || count > truth.hi) {
      ++sum.countOutsideTrueBand;
    }

    const Reference ref = est.reference();
    const BandMonitor before = mon;
    const MonitorVerdict v = mon.check(static_cast<std::uint32_t>(count), periods, ref);
    if (v.checked) {
      ++sum.checked;
      if (v.low || v.high) {
        ++sum.falseAlarms;
      }
      if (v.bandLo > truth.lo || v.bandHi < truth.hi) {
        ++sum.bandMissesTruth;
      }
      if (count == v.bandLo || count == v.bandHi) {
        ++sum.samplesAtBandEdge;
      }
      const auto twoU = static_cast<std::int64_t>(rwtacho::testing::ceilQ16(2U * v.uncertaintyQ16));
      if (static_cast<std::int64_t>(v.bandHi) > truth.hi + twoU ||
          static_cast<std::int64_t>(v.bandLo) < truth.lo - twoU) {
        ++sum.bandTooWide;
      }
      BandMonitor probe = before;
      const MonitorVerdict hi = probe.check(static_cast<std::uint32_t>(truth.hi + twoU + 1), periods, ref);
      if (!hi.high) {
        ++sum.probeNotFlagged;
      }
      if (truth.lo - twoU - 1 >= 0) {
        probe = before;
        const MonitorVerdict lo = probe.check(static_cast<std::uint32_t>(truth.lo - twoU - 1), periods, ref);
        if (!lo.low) {
          ++sum.probeNotFlagged;
        }
      }
    }
    est.update(static_cast<std::uint32_t>(count), periods);
  }
  CHECK_FALSE(mon.faultLatched());
  UNSIGNED_LONGS_EQUAL(0U, mon.violationsLow() + mon.violationsHigh());
  ++sum.wheels;
}

void expectGuarantees(const Summary& s, std::uint32_t wheels) {
  char line[160];
  (void)std::snprintf(line, sizeof line, "%u wheels, %llu samples, %llu checked, %llu at a band edge",
                      static_cast<unsigned>(s.wheels), static_cast<unsigned long long>(s.samples),
                      static_cast<unsigned long long>(s.checked), static_cast<unsigned long long>(s.samplesAtBandEdge));
  UT_PRINT(line);
  UNSIGNED_LONGS_EQUAL(wheels, s.wheels);
  CHECK_TRUE(s.checked > s.samples / 3U);  // not vacuous: most samples were checked
  CHECK_TRUE(s.samplesAtBandEdge > 0U);    // and healthy counts do reach the band's edges
  UNSIGNED_LONGS_EQUAL(0U, s.countOutsideTrueBand);
  UNSIGNED_LONGS_EQUAL(0U, s.falseAlarms);
  UNSIGNED_LONGS_EQUAL(0U, s.bandMissesTruth);
  UNSIGNED_LONGS_EQUAL(0U, s.bandTooWide);
  UNSIGNED_LONGS_EQUAL(0U, s.probeNotFlagged);
}

MonitorVerdict checkOnce(std::uint32_t count, std::uint64_t xQ16, std::uint64_t uQ16, std::uint64_t eQ16,
                         std::uint16_t periods = 1U) {
  BandMonitor m;
  m.configure(MonitorConfig{eQ16, 1U, 1U, 0U, 0U});
  return m.check(count, periods, Reference{true, xQ16, uQ16, 0U, 0U, 0U});
}
}  // namespace

TEST_GROUP(BandMonitor){};

TEST(BandMonitor, NoFalseAlarmForRandomHealthyWheelsAtConstantSpeed) {
  Rng rng(0xBA2D0001U);
  Summary s;
  for (int i = 0; i < 5000; ++i) {
    runHealthyWheel(rng, Scenario{false, false}, s);
  }
  expectGuarantees(s, 5000U);
}

TEST(BandMonitor, NoFalseAlarmForRandomHealthyWheelsOnRampsWithinMaxAccel) {
  Rng rng(0xBA2D0002U);
  Summary s;
  for (int i = 0; i < 5000; ++i) {
    runHealthyWheel(rng, Scenario{true, false}, s);
  }
  expectGuarantees(s, 5000U);
}

TEST(BandMonitor, NoFalseAlarmWhenSamplesSpanSeveralPeriods) {
  Rng rng(0xBA2D0003U);
  Summary s;
  for (int i = 0; i < 2000; ++i) {
    runHealthyWheel(rng, Scenario{true, true}, s);
  }
  expectGuarantees(s, 2000U);
}

TEST(BandMonitor, IdealModeGivesNToNPlusOne) {
  // e = 0 and an exact reference: x = N + f with 0 < f < 1 allows exactly N and N+1 (eq 10).
  Rng rng(0xBA2D0004U);
  for (int i = 0; i < 5000; ++i) {
    const std::uint64_t n = rng.uniform(0U, 20'000U);
    const std::uint64_t f = rng.uniform(1U, kOne - 1U);
    const MonitorVerdict v = checkOnce(static_cast<std::uint32_t>(n), n * kOne + f, 0U, 0U);
    UNSIGNED_LONGS_EQUAL(n, v.bandLo);
    UNSIGNED_LONGS_EQUAL(n + 1U, v.bandHi);
    CHECK_FALSE(v.low || v.high);
    CHECK_TRUE(checkOnce(static_cast<std::uint32_t>(n + 2U), n * kOne + f, 0U, 0U).high);
    if (n > 0U) {
      CHECK_TRUE(checkOnce(static_cast<std::uint32_t>(n - 1U), n * kOne + f, 0U, 0U).low);
    }
  }
  // an integer x leaves no room at all: mcnt = N exactly (phi_rem = 0)
  const MonitorVerdict exact = checkOnce(7U, 7U * kOne, 0U, 0U);
  UNSIGNED_LONGS_EQUAL(7U, exact.bandLo);
  UNSIGNED_LONGS_EQUAL(7U, exact.bandHi);
}

TEST(BandMonitor, NonuniformBandNarrowsAsTable8Says) {
  // P = 18, theta_e = 1 deg: e = 0.1 spacing. The -1 count needs phi_rem < 2 theta_e
  // (f < 0.1) and the +2 count phi_rem > 360/P - 2 theta_e (f > 0.9); else N..N+1 (Table 8).
  const std::uint64_t e = rwtacho::model::fixed::misplacementQ16(1000U, 18U);
  DOUBLES_EQUAL(0.1, static_cast<double>(e) / 65536.0, 1.0 / 65536.0);
  const std::uint64_t n = 5U;
  for (std::uint64_t f = 1U; f < kOne; f += 97U) {
    const MonitorVerdict v = checkOnce(static_cast<std::uint32_t>(n), n * kOne + f, 0U, e);
    const double frac = static_cast<double>(f) / 65536.0;
    const std::uint32_t lo = frac < 0.1 - 2.0 / 65536.0 ? 4U : (frac > 0.1 + 2.0 / 65536.0 ? 5U : v.bandLo);
    const std::uint32_t hi = frac > 0.9 + 2.0 / 65536.0 ? 7U : (frac < 0.9 - 2.0 / 65536.0 ? 6U : v.bandHi);
    UNSIGNED_LONGS_EQUAL(lo, v.bandLo);
    UNSIGNED_LONGS_EQUAL(hi, v.bandHi);
    CHECK_TRUE(v.bandLo >= n - 1U && v.bandHi <= n + 2U);  // eq 20 at worst
  }
}

TEST(BandMonitor, BandScalesWithPeriodsAndDriftAllowance) {
  // x = 2.5 counts/period, u = 0, a = 0.25 counts/period^2, lag = 6, k = 2 periods:
  // U = k u + k a (lag + k)/2 = 2 * 0.25 * 8 / 2 = 2 counts; band floor(5 - 2) .. ceil(5 + 2).
  BandMonitor m;
  m.configure(MonitorConfig{0U, 1U, 1U, 0U, 0U});
  const MonitorVerdict v = m.check(5U, 2U, Reference{true, 2U * kOne + kOne / 2U, 0U, kOne / 4U, 6U, 0U});
  UNSIGNED_LONGS_EQUAL(2U * kOne, v.uncertaintyQ16);
  UNSIGNED_LONGS_EQUAL(3U, v.bandLo);
  UNSIGNED_LONGS_EQUAL(7U, v.bandHi);
}

TEST(BandMonitor, InvalidReferenceIsNotChecked) {
  BandMonitor m;
  m.configure(MonitorConfig{0U, 1U, 1U, 0U, 0U});
  const MonitorVerdict v = m.check(1'000'000U, 1U, Reference{false, kOne, 0U, 0U, 0U, 0U});
  CHECK_FALSE(v.checked);
  CHECK_FALSE(v.low || v.high);
  CHECK_FALSE(m.faultLatched());
  UNSIGNED_LONGS_EQUAL(0U, m.violationsHigh());
  const MonitorVerdict z = m.check(1'000'000U, 0U, Reference{true, kOne, 0U, 0U, 0U, 0U});  // zero periods
  CHECK_FALSE(z.checked);
}

TEST(BandMonitor, PersistenceLatchesAfterConsecutiveViolationsAndClearsAfterGoodRun) {
  BandMonitor m;
  m.configure(MonitorConfig{0U, 3U, 2U, 0U, 0U});
  const Reference ref{true, 10U * kOne + 1U, 0U, 0U, 0U, 0U};  // healthy: 10 or 11
  CHECK_FALSE(m.check(20U, 1U, ref).low);
  CHECK_FALSE(m.faultLatched());
  (void)m.check(20U, 1U, ref);
  CHECK_FALSE(m.faultLatched());
  UNSIGNED_LONGS_EQUAL(2U, m.consecutive());
  (void)m.check(10U, 1U, ref);  // a good sample breaks the run
  UNSIGNED_LONGS_EQUAL(0U, m.consecutive());
  (void)m.check(0U, 1U, ref);
  (void)m.check(0U, 1U, ref);
  CHECK_FALSE(m.faultLatched());
  (void)m.check(30U, 1U, ref);  // third consecutive (low, low, high)
  CHECK_TRUE(m.faultLatched());
  (void)m.check(11U, 1U, ref);  // one good: still latched (clear needs 2)
  CHECK_TRUE(m.faultLatched());
  (void)m.check(30U, 1U, ref);  // a violation resets the good run
  (void)m.check(11U, 1U, ref);
  CHECK_TRUE(m.faultLatched());
  (void)m.check(10U, 1U, ref);  // second consecutive good sample
  CHECK_FALSE(m.faultLatched());
}

TEST(BandMonitor, CountsViolationsAndKeepsHighWaterMark) {
  BandMonitor m;
  m.configure(MonitorConfig{0U, 1U, 1U, 0U, 0U});
  const Reference ref{true, 10U * kOne + 1U, 0U, 0U, 0U, 0U};
  for (int i = 0; i < 4; ++i) {
    (void)m.check(3U, 1U, ref);
  }
  (void)m.check(10U, 1U, ref);
  for (int i = 0; i < 2; ++i) {
    (void)m.check(50U, 1U, ref);
  }
  UNSIGNED_LONGS_EQUAL(4U, m.violationsLow());
  UNSIGNED_LONGS_EQUAL(2U, m.violationsHigh());
  UNSIGNED_LONGS_EQUAL(2U, m.consecutive());
  UNSIGNED_LONGS_EQUAL(4U, m.maxConsecutive());
  m.reset();
  UNSIGNED_LONGS_EQUAL(0U, m.violationsLow() + m.violationsHigh() + m.maxConsecutive());
}

TEST(BandMonitor, ConsecutiveCounterSaturatesInsteadOfWrapping) {
  BandMonitor m;
  m.configure(MonitorConfig{0U, 1U, 1U, 0U, 0U});
  const Reference ref{true, 10U * kOne + 1U, 0U, 0U, 0U, 0U};
  for (std::uint32_t i = 0U; i < 70'000U; ++i) {
    (void)m.check(0U, 1U, ref);
  }
  UNSIGNED_LONGS_EQUAL(UINT16_MAX, m.consecutive());
  UNSIGNED_LONGS_EQUAL(UINT16_MAX, m.maxConsecutive());
  UNSIGNED_LONGS_EQUAL(70'000U, m.violationsLow());
}

TEST(BandMonitor, ZeroPersistenceIsTreatedAsOne) {
  BandMonitor m;
  m.configure(MonitorConfig{0U, 0U, 0U, 0U, 0U});
  const Reference ref{true, 10U * kOne + 1U, 0U, 0U, 0U, 0U};
  (void)m.check(0U, 1U, ref);
  CHECK_TRUE(m.faultLatched());
  (void)m.check(10U, 1U, ref);
  CHECK_FALSE(m.faultLatched());
}

TEST(BandMonitor, HugeReferenceDoesNotOverflow) {
  // A misconfigured reference saturates instead of wrapping into a narrow band.
  BandMonitor m;
  m.configure(MonitorConfig{UINT64_MAX, 1U, 1U, 0U, 0U});
  const MonitorVerdict v = m.check(5U, 16U, Reference{true, UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT32_MAX, 0U});
  CHECK_TRUE(v.checked);
  UNSIGNED_LONGS_EQUAL(0U, v.bandLo);
  CHECK_TRUE(v.bandHi > 5U);
  CHECK_FALSE(v.low || v.high);
}
