// Where a dead pulse can be told apart from a healthy wheel, and where no check can
// (docs/accuracy.md, "Reading the goals", goal 3), on exact edge timelines computed here: a
// uniform wheel at one gap per T timer ticks (1 MHz), a tick every Ts; from an onset on, pulse k
// gives no edge.
//   * Timing (capture path). A healthy wheel that zig-zags at the acceleration a' = 1/(2 T^2)
//     spacings per tick^2 (speed 3/4 <-> 5/4 spacing per T, one gap each way) covers every gap
//     in exactly T, and, slowing down for T and speeding up for T, covers one gap in exactly 2T.
//     Its edges are a dead pulse's at constant speed, tick for tick. So with an acceleration
//     bound a >= a' (a T^2 >= 1/2) no timing check can flag the dead pulse without flagging that
//     healthy wheel; with a < a' the capture path must flag it within two revolutions, with
//     its index. The construction is checked gap by gap in exact integers.
//   * Counts only. At m whole pulses per sample the counts of a dead-pulse wheel are exactly
//     those of a healthy uniform wheel at the constant speed m (P - 1)/P (both are the sequence
//     m, ..., m, m - 1 at the same samples): no count-only check can flag it at any acceleration
//     bound, zero included.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "capture_task.hpp"
#include "static_rig.hpp"

using rwtacho::core::CaptureTimer;
using rwtacho::core::ConfigError;
using rwtacho::core::EstimatorKind;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoTelemetry;
namespace status = rwtacho::core::status;

namespace {

constexpr std::int64_t kUsPerS = 1'000'000;

/// A uniform wheel's edges, one gap per `gapTicks`, from `phaseTicks` on; from slot `onset` on,
/// pulse `dead` (slot mod P) gives none. The first edge is pulse index 0.
struct DeadPulseTimeline {
  std::uint32_t pulses;
  std::int64_t gapTicks;
  std::int64_t phaseTicks;
  std::int64_t onset;  // first slot at which the pulse is dead (a large value: never)
  std::uint32_t dead;
  std::int64_t slot = 0;  // next slot to emit

  bool live(std::int64_t j) const { return j < onset || static_cast<std::uint32_t>(j % pulses) != dead; }
  std::int64_t timeOf(std::int64_t j) const { return phaseTicks + j * gapTicks; }
};

/// A SpeedTask with a capture path on a 1 MHz 32-bit timer (capture_task.hpp), fed with a
/// timeline's edges.
struct TimelineRig : rwtacho::testing::CaptureTask {
  DeadPulseTimeline line;
  std::int64_t periodTicks;
  std::uint32_t seq = 0U;  // edges the counter saw

  TimelineRig(const TachoConfig& c, const DeadPulseTimeline& l)
      : CaptureTask(CaptureTimer{1'000'000U, 32U}), line(l), periodTicks(c.samplePeriodUs) {
    start(c, seq, 0U);
  }
  const TachoTelemetry& step() {
    const std::int64_t now = static_cast<std::int64_t>(tick) * periodTicks;
    while (line.timeOf(line.slot) <= now) {
      if (line.live(line.slot)) {
        ++seq;
        push(seq, static_cast<std::uint32_t>(line.timeOf(line.slot)));
      }
      ++line.slot;
    }
    return sample(seq, static_cast<std::uint32_t>(now));
  }
};

TachoConfig config(std::uint32_t pulses, std::uint32_t tsUs, std::uint32_t maxAccelRpmPerSec) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.pulsesPerRev = pulses;
  c.samplePeriodUs = tsUs;
  c.windowSamples = 4U;
  c.thetaEMilliDeg = 1'000U;  // the wheel is uniform; the task allows 1 deg
  c.maxAccelRpmPerSec = maxAccelRpmPerSec;
  c.estimator = EstimatorKind::Calibrated;
  return c;
}

/// The zig-zag wheel of the header, gap by gap, in exact integers: angle unit 1/(4 T^2) of a
/// spacing, speed unit T of those per tick, acceleration +-2 units per tick^2 (= a'). Checks that
/// it covers exactly one spacing (4 T^2) in each of the timeline's intervals (T, or 2T where
/// the dead pulse was) with its speed above zero, for `slots` slots. Returns the number of
/// intervals checked (0: the construction failed).
std::uint32_t zigZagCoversEveryGap(const DeadPulseTimeline& l, std::int64_t slots) {
  const std::int64_t t = l.gapTicks;
  const std::int64_t spacing = 4 * t * t;
  const auto dist = [t](std::int64_t speed, std::int64_t accel, std::int64_t ticks) {
    return speed * t * ticks + accel * ticks * ticks / 2;  // speed in units of T per tick
  };
  // Accelerate through a gap from 3 to 5, decelerate from 5 to 3; a gap of 2T starts at 3, slows
  // to 1 and returns to 3. Phase: interval f (the first 2T one) must follow a deceleration, so
  // interval i < f starts at 5 when f - 1 - i is even.
  std::int64_t f = -1;
  std::int64_t prevLive = -1;
  std::int64_t intervals = 0;
  for (std::int64_t j = 0; j < slots && f < 0; ++j) {
    if (l.live(j)) {
      if (prevLive >= 0) {
        f = j - prevLive == 2 ? intervals : f;
        ++intervals;
      }
      prevLive = j;
    }
  }
  std::int64_t speed = f <= 0 || (f - 1) % 2 != 0 ? 3 : 5;
  std::uint32_t checked = 0U;
  prevLive = -1;
  for (std::int64_t j = 0; j < slots; ++j) {
    if (!l.live(j)) {
      continue;
    }
    if (prevLive < 0) {
      prevLive = j;
      continue;
    }
    const std::int64_t gaps = j - prevLive;
    std::int64_t covered = 0;
    if (gaps == 1) {
      const std::int64_t accel = speed == 3 ? 2 : -2;
      if (speed != 3 && speed != 5) {
        return 0U;
      }
      covered = dist(speed, accel, t);
      speed += accel;  // 2 units per tick^2 for T ticks: 2 speed units of T
    } else if (gaps == 2) {
      if (speed != 3) {
        return 0U;  // a slow gap must start at 3/4 of the mean speed
      }
      covered = dist(3, -2, t) + dist(1, 2, t);  // 3 -> 1 -> 3, lowest speed 1/4 of the mean
    } else {
      return 0U;
    }
    if (covered != spacing) {
      return 0U;
    }
    ++checked;
    prevLive = j;
  }
  return checked;
}

/// a' in rpm/s * 1e3: one spacing is 1/P rev, a' = 1/(2 T^2) spacings per s^2 -> 60/(2 P T^2) rpm/s.
std::int64_t mimicMilliRpmPerSec(std::uint32_t pulses, std::int64_t gapTicks) {
  return 30 * kUsPerS * kUsPerS * 1000 / (static_cast<std::int64_t>(pulses) * gapTicks * gapTicks);
}

struct Case {
  std::uint32_t pulses;
  std::uint32_t tsUs;
  std::int64_t gapTicks;  // 1.05 pulses per sample
};
const Case kCases[] = {{18U, 100'000U, 95'240},  {24U, 100'000U, 95'240},  {30U, 100'000U, 95'240},
                       {18U, 125'000U, 119'050}, {24U, 125'000U, 119'050}, {30U, 125'000U, 119'050}};

/// Runs a learned wheel into a dead pulse; the sample (1-based) after the onset at which the
/// pulse health first flags anything, 0 when not within `revs` revolutions; `index` the index named.
std::uint32_t runDeadPulse(const Case& c, std::uint32_t maxAccel, std::uint32_t revs, std::uint32_t& index,
                           bool& spurious) {
  const std::uint32_t dead = c.pulses / 3U;
  const std::int64_t learnSlots = 13 * static_cast<std::int64_t>(c.pulses);
  DeadPulseTimeline l{c.pulses, c.gapTicks, 12'345, learnSlots + dead, dead};
  TimelineRig& r = rwtacho::testing::freshRig<TimelineRig>(config(c.pulses, c.tsUs, maxAccel), l);
  CHECK_TRUE(r.configured == ConfigError::Ok);
  const std::int64_t onsetTicks = l.timeOf(learnSlots + dead);
  while (static_cast<std::int64_t>(r.tick) * c.tsUs < onsetTicks) {
    const TachoTelemetry& t = r.step();
    CHECK_FALSE(t.missingPulses + t.spuriousEdges > 0U);
  }
  CHECK_TRUE((r.task.telemetry().status & status::kPatternLearned) != 0U);
  const auto samples = static_cast<std::uint32_t>(revs * c.pulses * c.gapTicks / c.tsUs + 1);
  for (std::uint32_t n = 1U; n <= samples; ++n) {
    const TachoTelemetry& t = r.step();
    if (t.missingPulses + t.spuriousEdges > 0U) {
      index = t.pulseFaultIndex;
      spurious = t.spuriousEdges > 0U;
      return n;
    }
  }
  return 0U;
}

}  // namespace

TEST_GROUP(DeadPulseDecidability){};

// The zig-zag wheel is a healthy wheel within a' whose edges are the dead pulse's, tick for
// tick; with the bound at or above a' the capture path does not flag it (it would flag that
// healthy wheel too), however long it runs.
TEST(DeadPulseDecidability, HealthyZigZagDrawsTheDeadPulsesEdgesAndIsNotFlagged) {
  for (const Case& c : kCases) {
    const std::int64_t slots = 16 * static_cast<std::int64_t>(c.pulses);
    const DeadPulseTimeline l{c.pulses, c.gapTicks, 12'345, 13 * static_cast<std::int64_t>(c.pulses) + c.pulses / 3U,
                              c.pulses / 3U};
    CHECK_TRUE(zigZagCoversEveryGap(l, slots) > 15U * c.pulses - 3U);
    // the bound the benchmark uses, 200 rpm/s, is above a' here (110-184 rpm/s at Ts 0.1 s)
    const std::int64_t mimic = mimicMilliRpmPerSec(c.pulses, c.gapTicks);
    CHECK_TRUE(mimic <= 200'000);
    std::uint32_t index = 0U;
    bool spurious = false;
    const auto boundRpmPerSec = static_cast<std::uint32_t>((mimic + 999) / 1000);  // a' rounded up
    UNSIGNED_LONGS_EQUAL(0U, runDeadPulse(c, boundRpmPerSec, 3U, index, spurious));
    UNSIGNED_LONGS_EQUAL(0U, runDeadPulse(c, 200U, 3U, index, spurious));
  }
}

// Below a' (at 95 % of it; 98 % measured) the same edges are no healthy wheel's: the dead pulse is flagged within two
// revolutions, as a missing pulse, with its index, at 1.05 pulses per sample.
TEST(DeadPulseDecidability, BelowTheZigZagsAccelerationTheDeadPulseIsFlaggedWithItsIndex) {
  for (const Case& c : kCases) {
    const std::int64_t mimic = mimicMilliRpmPerSec(c.pulses, c.gapTicks);
    const auto bound = static_cast<std::uint32_t>(mimic * 95 / 100 / 1000);  // 95 % of a'
    std::uint32_t index = 0U;
    bool spurious = false;
    const std::uint32_t at = runDeadPulse(c, bound, 2U, index, spurious);
    CHECK_TRUE(at != 0U);
    CHECK_FALSE(spurious);
    UNSIGNED_LONGS_EQUAL(c.pulses / 3U, index);
  }
}

namespace {
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}
}  // namespace

// Counts only, m whole pulses per sample: the dead-pulse wheel (uniform, pulse k dead, angle
// phi + m n spacings at tick n) and the healthy uniform wheel at m (P - 1)/P spacings per sample
// with its angle at tick n at psi + m (P - 1) n / P (psi = (k - phi)/P less one unit) count
// exactly the same in every sample: the live pulses up to x are floor(x) - floor((x - k)/P), and
// floor(phi + m n) - floor((phi + m n - k)/P) = floor(phi) + ceil(m n (P - 1)/P + (k - phi)/P),
// which is floor(phi) + 1 + floor(m n (P - 1)/P + psi) (psi one unit below (k - phi)/P).
TEST(DeadPulseDecidability, AtWholePulsesPerSampleTheCountsAreAHealthySlowerWheels) {
  const std::uint32_t pulsesList[] = {18U, 24U, 30U};
  const std::int64_t perSample[] = {1, 2, 3, 5};
  constexpr std::int64_t kK = 1'000'003;  // angle units per 1/P spacing: a spacing is Q = P K units
  std::uint64_t lcg = 0x5EEDULL;
  for (const std::uint32_t pu : pulsesList) {
    const auto p = static_cast<std::int64_t>(pu);
    const std::int64_t q = p * kK;
    for (const std::int64_t m : perSample) {
      for (std::int64_t trial = 0; trial < 4; ++trial) {
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        const auto k = static_cast<std::int64_t>((lcg >> 33U) % pu);
        const auto phiP = static_cast<std::int64_t>((lcg >> 13U) % static_cast<std::uint64_t>(kK * 3));  // phi / P
        const std::int64_t phi = p * phiP;                                                               // units
        const std::int64_t psi = k * kK - phiP - 1;
        const auto live = [q, p, k](std::int64_t x) { return floorDiv(x, q) - floorDiv(x - k * q, p * q); };
        const auto healthy = [q](std::int64_t y) { return floorDiv(y, q); };
        std::uint32_t short1 = 0U;
        for (std::int64_t n = 1; n <= 12 * p; ++n) {
          const std::int64_t dead = live(phi + m * q * n) - live(phi + m * q * (n - 1));
          const std::int64_t ok = healthy(psi + m * (p - 1) * kK * n) - healthy(psi + m * (p - 1) * kK * (n - 1));
          LONGS_EQUAL(dead, ok);
          short1 += dead == m - 1 ? 1U : 0U;
        }
        UNSIGNED_LONGS_EQUAL(12U * static_cast<std::uint32_t>(m), short1);  // one short sample per revolution
      }
    }
  }
}
