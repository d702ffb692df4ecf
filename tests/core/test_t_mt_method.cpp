// T-method and M/T-method (include/rwtacho/core/t_method.hpp, mt_method.hpp) over EdgeTrack, on
// exact captured-edge streams (capture_wheel.hpp).
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "capture_wheel.hpp"
#include "rwtacho/core/edge_track.hpp"
#include "rwtacho/core/mt_method.hpp"
#include "rwtacho/core/t_method.hpp"
#include "rwtacho/model/equations.hpp"
#include "static_rig.hpp"
#include "test_support.hpp"

using rwtacho::core::EdgeTrack;
using rwtacho::core::EdgeTrackConfig;
using rwtacho::core::MtParams;
using rwtacho::core::PeriodTicks;
using rwtacho::core::Rotation;
using rwtacho::core::SpeedEstimate;
using rwtacho::testing::CaptureWheel;
using rwtacho::testing::EdgeSample;
using rwtacho::testing::Rng;

namespace {
constexpr std::int64_t kRev = CaptureWheel::kRev;

struct Rig {
  EdgeTrack track;
  CaptureWheel wheel;
  PeriodTicks period;
  std::uint32_t pulses;
  EdgeSample s{};
  std::int64_t phiAt[256] = {};
  std::uint32_t ticks = 0U;
  Rig(std::uint32_t p, const std::int64_t* offsets, std::uint32_t tsUs, std::uint32_t hz, std::uint8_t bits,
      std::uint32_t thetaMdeg, std::int64_t start)
      : wheel(p, offsets, static_cast<std::int64_t>(std::uint64_t{tsUs} * hz / 1'000'000U), bits, start),
        period{std::uint64_t{tsUs} * hz},
        pulses(p) {
    track.configure(
        EdgeTrackConfig{p, bits, rwtacho::model::fixed::misplacementQ16(thetaMdeg, p), 16'384U, 6'554U, 0U, period.num},
        nullptr);
    track.onTick(wheel.tickRaw());
    phiAt[0] = wheel.phi();
  }
  void step(std::uint32_t dropEvery = 0U) {
    wheel.turn(s);
    track.beginSample(Rotation::Forward, false);
    for (std::uint32_t i = 0U; i < s.edges; ++i) {
      if (dropEvery != 0U && s.edge[i].seq % dropEvery == 0U) {
        continue;  // the ring dropped this timestamp
      }
      track.onEdge(s.edge[i]);
    }
    track.onTick(s.tickRaw);
    ++ticks;
    phiAt[ticks & 255U] = wheel.phi();
  }
  bool holdsOverWindow(const SpeedEstimate& e, std::uint32_t w) const {
    const std::uint64_t t = rwtacho::testing::trueMeanQ16(phiAt[ticks & 255U] - phiAt[(ticks - w) & 255U], pulses, w);
    const std::uint64_t err = e.xQ16 > t ? e.xQ16 - t : t - e.xQ16;
    return err < e.uQ16 + 1U;
  }
};
}  // namespace

TEST_GROUP(TMethod){};

// One revolution of edges spans exactly 360 deg whatever the misplacement: at constant speed
// the T-method over P edges is exact to the timer tick.
TEST(TMethod, OneRevolutionIsExactForAnyMisplacement) {
  Rng rng(0x7E7ULL);
  for (std::uint32_t trial = 0U; trial < 20U; ++trial) {
    const auto p = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    std::int64_t offsets[64];
    rwtacho::testing::randomOffsets(rng, p, 180'000U / p - 1U, offsets);
    Rig& r = rwtacho::testing::freshRig<Rig>(p, offsets, 100'000U, 1'000'000U, 32U, 180'000U / p - 1U,
                                             rng.uniformSigned(0, kRev - 1));
    r.wheel.setRate(static_cast<std::int64_t>(rng.uniform(6U, 1'500U)) * 600'000'000LL);  // 6..1500 rpm
    for (std::uint32_t n = 0U; n < 40U; ++n) {
      r.step();
    }
    const SpeedEstimate rev = rwtacho::core::tEstimate(r.track, p, r.period);
    const SpeedEstimate one = rwtacho::core::tEstimate(r.track, 1U, r.period);
    if (!rev.valid) {
      continue;  // slower than one revolution in 40 periods
    }
    CHECK_EQUAL(0U, rev.angleErrQ16);
    CHECK_TRUE(r.holdsOverWindow(rev, 1U));  // constant speed: any interval's mean is the rate
    CHECK_TRUE(rwtacho::testing::holdsOverEdges(r.wheel, rev, p, 100'000.0));
    if (one.valid) {  // (two pulses misplaced towards each other can be < 2 timer ticks apart)
      CHECK_TRUE(r.holdsOverWindow(one, 1U));
      CHECK_TRUE(one.uQ16 > rev.uQ16);  // one gap carries e
    }
    CHECK_EQUAL(0U, r.track.health().faults);  // theta_e up to 180/P is healthy
  }
}

TEST_GROUP(MtMethod){};

// The plain M/T method's claim (misplacement e of the end pulses, one tick, the window offset)
// holds on every sample of random wheels, 16- and 32-bit timers, with dropped timestamps.
TEST(MtMethod, ClaimHoldsOnEverySample) {
  Rng rng(0x3737ULL);
  std::uint32_t checked = 0U;
  for (std::uint32_t trial = 0U; trial < 24U; ++trial) {
    const auto p = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    const auto theta = static_cast<std::uint32_t>(rng.uniform(0U, 180'000U / p - 1U));
    std::int64_t offsets[64];
    rwtacho::testing::randomOffsets(rng, p, theta, offsets);
    const bool narrow = rng.chance(50U);
    Rig& r = rwtacho::testing::freshRig<Rig>(p, offsets, 100'000U, narrow ? 500'000U : 1'000'000U, narrow ? 16U : 32U,
                                             theta, rng.uniformSigned(0, kRev - 1));
    r.wheel.setRate(static_cast<std::int64_t>(rng.uniform(1'000U, 1'500'000U)) * 600'000);  // 1..1500 rpm
    const auto w = static_cast<std::uint16_t>(rng.uniform(1U, 20U));
    const MtParams mt{w, r.period, 0U};
    const std::uint32_t drop = rng.chance(30U) ? 7U : 0U;
    for (std::uint32_t n = 0U; n < 60U; ++n) {
      r.step(drop);
      const SpeedEstimate e = rwtacho::core::mtEstimate(r.track, mt, nullptr);
      if (n >= w && e.valid) {
        CHECK_TRUE(rwtacho::testing::holdsOverEdges(r.wheel, e, p, static_cast<double>(r.period.num) / 1e6));
        // and about the window, with an acceleration bound (constant speed: any bound > 0)
        const SpeedEstimate ew = rwtacho::core::mtEstimate(r.track, MtParams{w, r.period, 1U}, nullptr);
        CHECK_TRUE(ew.valid);
        CHECK_TRUE(r.holdsOverWindow(ew, w));
        ++checked;
      }
    }
  }
  CHECK_TRUE(checked > 800U);
}

// Fewer edges than samples (0.3 pulse per sample): the window may hold no edge; the last two
// edges (the T-method) are used and the claim still holds at constant speed.
TEST(MtMethod, BelowOnePulsePerWindowUsesTheLastInterval) {
  std::int64_t offsets[18] = {};
  offsets[3] = 900'000'000;
  Rig& r = rwtacho::testing::freshRig<Rig>(18U, offsets, 100'000U, 1'000'000U, 32U, 1'000U, 0);
  r.wheel.setRate(6'000'000'000LL);  // 6 deg = 0.3 spacing per period
  std::uint32_t valid = 0U;
  for (std::uint32_t n = 0U; n < 100U; ++n) {
    r.step();
    const SpeedEstimate e = rwtacho::core::mtEstimate(r.track, MtParams{1U, r.period, 0U}, nullptr);
    if (e.valid) {
      CHECK_TRUE(rwtacho::testing::holdsOverEdges(r.wheel, e, 18U, 100'000.0));
      ++valid;
    }
  }
  CHECK_TRUE(valid > 90U);
}

// Dropped timestamps do not lose the pulse numbering: the sequence numbers say how many pulses
// passed, so after a drop the edge is still labelled with its physical pulse.
TEST(MtMethod, DroppedTimestampsKeepThePulseNumbering) {
  std::int64_t offsets[18] = {};
  Rig& r = rwtacho::testing::freshRig<Rig>(18U, offsets, 100'000U, 1'000'000U, 32U, 1'000U,
                                           500'000'000);  // first edge: pulse 1
  r.wheel.setRate(600'000'000LL * 100);                   // 100 rpm: 3 pulses/period
  for (std::uint32_t n = 0U; n < 30U; ++n) {
    r.step(5U);
  }
  rwtacho::core::EdgeRecord last{};
  CHECK_TRUE(r.track.edge(0U, last));
  // the wheel crossed edgeTotal() pulses since start, the first being physical pulse 1 = label 0;
  // the newest recorded edge is the last one unless its timestamp was dropped
  const std::uint32_t n = r.wheel.edgeTotal();
  CHECK_EQUAL((n % 5U == 0U ? n - 2U : n - 1U) % 18U, last.pulse);
  CHECK_TRUE(r.track.health().droppedEdges > 0U);
  CHECK_EQUAL(0U, r.track.health().faults);
}
