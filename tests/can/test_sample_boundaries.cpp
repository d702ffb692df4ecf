// The grid placement of decoded telemetry samples (can/sample_boundaries.hpp): from the count at
// each tick's instant as the node took it and the nearest edges there, every kept count is
// exactly the pulses between two tick instants on a line of the wheel's clock, whatever the
// node's latching delay; what cannot be made exact is left out. The edges come from this file's own generator, not the
// simulator.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "rwtacho/can/sample_boundaries.hpp"
#include "rwtacho/can/wheel_clock.hpp"

using namespace rwtacho::can;

namespace {

/// A misplaced tacho at constant speed, on the wheel's clock (whole us, cut down as the wheel
/// stamps them), and a node that latches at each tick the total some `staleUs(k)` before it.
struct Bench {
  double rpm = 611.0;
  int p = 18;
  std::int64_t tsUs = 20000;
  std::int64_t clockOffsetUs = 16700000;  // wheel clock - tick: near the 2^24 us wrap
  double firstEdgeUs = 333.0;             // the edges' phase against the ticks
  std::vector<std::int64_t> edges;        // wheel-clock edge times, us (edge n at edges[n - 1])

  void makeEdges(std::int64_t untilUs) {
    edges.clear();
    const double spacingUs = 60e6 / (rpm * p);
    const double offsets[] = {0.7,  -0.9, 0.2,  0.95, -0.4,  -0.1, 0.6,  -0.75, 0.3,
                              -0.5, 0.85, -0.2, 0.05, -0.95, 0.45, -0.6, 0.15,  0.8};
    for (int n = 0;; ++n) {
      const double deg = offsets[n % 18];
      const double t = static_cast<double>(clockOffsetUs) + firstEdgeUs + (n + deg / (360.0 / p)) * spacingUs;
      if (t > static_cast<double>(untilUs)) {
        break;
      }
      edges.push_back(static_cast<std::int64_t>(std::floor(t)));
    }
  }
  /// Edges at or before wheel-clock instant t (t a whole us plus a half: no ties).
  std::int64_t totalAt(double t) const {
    return std::upper_bound(edges.begin(), edges.end(), static_cast<std::int64_t>(std::floor(t))) - edges.begin();
  }
  static std::uint32_t wrap(std::int64_t t) { return static_cast<std::uint32_t>(t & 0xFFFFFF); }
  static std::uint32_t dist(std::int64_t d) { return d >= 1022 ? 1023U : static_cast<std::uint32_t>(d + 1); }
  /// The sets of `n` ticks; staleUs(k): how long before tick k's instant the latched total was
  /// read; jitterUs(k): how far the node's instant for tick k is off the wheel clock's tick.
  template <typename F, typename G>
  std::vector<SetBoundary> sets(int n, F staleUs, G jitterUs) {
    makeEdges(clockOffsetUs + (n + 2) * tsUs);
    std::vector<SetBoundary> v;
    std::int64_t prevTotal = 0;
    for (int k = 1; k <= n; ++k) {
      const std::int64_t tickUs = clockOffsetUs + k * tsUs;
      const std::int64_t total = totalAt(static_cast<double>(tickUs - staleUs(k)) + 0.5);
      SetBoundary s;
      s.rawIndex = static_cast<std::uint32_t>(k);
      s.index = static_cast<std::uint64_t>(k);
      s.isRow = k > 1;
      s.count = total - prevTotal;
      s.timed = true;
      s.offsetUs = -static_cast<double>(staleUs(k));
      s.edgeUs = wrap(edges[static_cast<std::size_t>(total - 1)]);
      // the node's TEL_EDGES for this tick (sent with the next set): the count at its instant
      const std::int64_t g = tickUs + jitterUs(k);
      const auto at = std::lower_bound(edges.begin(), edges.end(), g);  // first edge stamped >= g
      s.hasInstant = true;
      s.instantUs = wrap(g);
      if (at != edges.end() && *at != g && at != edges.begin()) {
        const std::int64_t there = at - edges.begin();  // edges stamped < g
        s.step = static_cast<std::int32_t>(there - total);
        s.beforeUs = dist(g - *(at - 1));
        s.afterUs = dist(*at - g);
      }
      v.push_back(s);
      prevTotal = total;
    }
    return v;
  }
};

/// The pulses between a row's two boundaries on the wheel's clock, as placed: each at its tick on
/// the fitted line, moved by the row's t minus its tick (a boundary at the node's instant). Row i
/// ends at set i + 1's boundary and starts at set i's (`startShiftUs`: that boundary's move).
std::int64_t truthBetween(const Bench& b, const PlacedSamples& r, std::uint64_t k, double endShiftUs = 0.0,
                          double startShiftUs = 0.0) {
  auto at = [&](std::uint64_t i, double shiftUs) {
    const std::int64_t tick = static_cast<std::int64_t>(i) * b.tsUs;
    std::int64_t rel = std::llround(r.lineA + r.lineB * static_cast<double>(tick));
    while (rel < b.clockOffsetUs - (1 << 23)) {  // the line is modulo 2^24 us: the bench's turn
      rel += 1 << 24;
    }
    while (rel >= b.clockOffsetUs + (1 << 23)) {
      rel -= 1 << 24;
    }
    return static_cast<double>(tick + rel) + shiftUs;
  };
  return b.totalAt(at(k, endShiftUs)) - b.totalAt(at(k - 1U, startShiftUs));
}

/// Row i's count as a reader of the count log sees it: from the previous row's t where the log is
/// contiguous, else from Ts before the row's own t (the first row, or after rows left out).
std::int64_t truthAsRead(const Bench& b, const PlacedSamples& r, const std::vector<SetBoundary>& sets, std::size_t i) {
  auto shift = [&](std::size_t row) { return (r.t[row] - static_cast<double>(sets[row + 1U].index) * 0.02) * 1e6; };
  const bool contiguous = i > 0U && r.keep[i - 1U] != 0 && r.t[i] - r.t[i - 1U] <= 1.5 * 0.02;
  return truthBetween(b, r, sets[i + 1U].index, shift(i), contiguous ? shift(i - 1U) : shift(i));
}

}  // namespace

TEST(SampleBoundaries, EveryKeptCountIsExactAtItsTickOnTheWheelClock) {
  Bench b;
  // the node's latching delay varies from 0.1 to 4.6 ms: its own counts are off by an edge often
  auto stale = [](int k) { return static_cast<std::int64_t>(100 + (k * 7919) % 14500); };
  // the node's estimate of the wheel clock wanders by up to 0.4 ms
  auto jitter = [](int k) { return static_cast<std::int64_t>(-300 + (k * 104729) % 400); };
  const std::vector<SetBoundary> sets = b.sets(1200, stale, jitter);
  const PlacedSamples r = placeSamples(sets, 0.02, BoundaryMode::Auto);
  ASSERT_TRUE(r.grid);
  ASSERT_EQ(r.keep.size(), 1199U);
  std::size_t kept = 0, nodeWrong = 0;
  for (std::size_t i = 0; i < r.keep.size(); ++i) {
    const std::uint64_t k = sets[i + 1U].index;
    EXPECT_NEAR(r.t[i], static_cast<double>(k) * 0.02, 0.001) << "on the line, or at the node's instant";
    if (r.keep[i] == 0) {
      continue;
    }
    ++kept;
    const double endShift = (r.t[i] - static_cast<double>(k) * 0.02) * 1e6;
    const double startShift = i > 0U ? (r.t[i - 1U] - static_cast<double>(k - 1U) * 0.02) * 1e6 : 0.0;
    EXPECT_EQ(r.count[i], truthBetween(b, r, k, endShift, startShift)) << "sample " << k;
    nodeWrong += sets[i + 1U].count != truthBetween(b, r, k, endShift, startShift) ? 1U : 0U;
  }
  EXPECT_GE(kept, 1195U) << "every boundary known: off the line at the node's instant";
  EXPECT_GE(nodeWrong, 300U) << "the node's own counts are off, by up to three edges";
  EXPECT_EQ(r.countsCorrected, nodeWrong);
  EXPECT_NEAR(r.clockOffsetUs, static_cast<double>(b.clockOffsetUs) - 100.0, 300.0);
  EXPECT_NEAR(r.clockRatePpm, 0.0, 20.0);
}

TEST(SampleBoundaries, ABoundaryOffTheLineIsAtTheNodesInstantAndAnUnknownOneLeavesItsTwoCountsOut) {
  Bench b;
  auto stale = [](int) { return std::int64_t{500}; };
  // the node's instant for tick 300 is 3 ms off the line: the boundary goes there, still exact
  std::vector<SetBoundary> sets = b.sets(600, stale, [](int k) { return std::int64_t{k == 300 ? 3000 : 0}; });
  sets[400].afterUs = 0U;  // the edge after tick 401's instant not known
  sets[500].step = -128;   // the count at tick 501's instant not known
  const PlacedSamples r = placeSamples(sets, 0.02, BoundaryMode::Auto);
  ASSERT_TRUE(r.grid);
  auto shift = [&](std::size_t row) { return (r.t[row] - static_cast<double>(sets[row + 1U].index) * 0.02) * 1e6; };
  for (std::size_t i = 0; i < r.keep.size(); ++i) {
    const std::uint64_t k = sets[i + 1U].index;
    const bool unknown = k == 401U || k == 402U || k == 501U || k == 502U;
    if (unknown) {
      EXPECT_EQ(r.keep[i], 0) << "sample " << k;
      continue;
    }
    EXPECT_EQ(r.keep[i], 1) << "sample " << k;
    const double endShift = shift(i), startShift = i > 0U ? shift(i - 1U) : 0.0;
    EXPECT_EQ(r.count[i], truthBetween(b, r, k, endShift, startShift)) << "sample " << k;
    if (k == 300U) {
      EXPECT_NEAR(endShift, 3000.0, 400.0) << "at the node's instant, 3 ms after the line's";
    } else {
      EXPECT_NEAR(endShift, 0.0, 1e-6) << "sample " << k;
    }
  }
  EXPECT_EQ(r.offGrid, 4U);
  EXPECT_EQ(r.boundariesMoved, 1U);
}

TEST(SampleBoundaries, EveryKeptCountStartsWhereAReaderOfTheLogPutsIt) {
  // A count log's reader (the analysis) starts a row at the previous row's t where the log is
  // contiguous, and Ts before its own t after a gap or at the first row. Here the instants of
  // tick 1 (before the first row) and of tick 253 (after rows 252 and 253 are left out: tick
  // 252's count is not known) are off the line by an edge and 0.2 ms, so the node's counts there
  // start at a moved boundary that no reader of the log can see.
  Bench b;
  auto stale = [](int) { return std::int64_t{500}; };
  auto jitter = [&b](int k) {
    if (k != 1 && k != 253) {
      return std::int64_t{0};
    }
    const std::int64_t tick = b.clockOffsetUs + k * b.tsUs;
    return *std::upper_bound(b.edges.begin(), b.edges.end(), tick + 100) - tick + 200;
  };
  std::vector<SetBoundary> sets = b.sets(400, stale, jitter);
  sets[251].step = -128;  // tick 252
  const PlacedSamples r = placeSamples(sets, 0.02, BoundaryMode::Auto);
  ASSERT_TRUE(r.grid);
  ASSERT_EQ(r.keep.size(), 399U);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < r.keep.size(); ++i) {
    if (r.keep[i] == 0) {
      continue;
    }
    ++kept;
    EXPECT_EQ(r.count[i], truthAsRead(b, r, sets, i)) << "sample " << sets[i + 1U].index;
  }
  EXPECT_EQ(r.keep[0], 0) << "the first row starts at tick 1's moved boundary";
  EXPECT_EQ(r.keep[252], 0) << "tick 254's row starts at tick 253's moved boundary, after a gap";
  EXPECT_GE(kept, 394U);
}

TEST(SampleBoundaries, AfterAGapBothBoundariesOfARowMayTakeOneShiftTheirEdgesAllow) {
  // The node's estimate of the wheel's clock starts 2.6 ms early and slews (WheelClock::kSlewPpm:
  // 1 us a sample) until tick 30: wherever an edge lies between a tick's line and node instants,
  // the boundary moves, by a shift 1 us unlike the one before, so no first row starts where a
  // reader puts it. Any instant between the same two edges has the same count: the first row and
  // the ones after it are kept with one shift for both boundaries, still exact as read.
  Bench b;
  auto stale = [](int) { return std::int64_t{500}; };
  const std::vector<SetBoundary> sets = b.sets(400, stale, [](int k) { return std::int64_t{k <= 30 ? -2600 + k : 0}; });
  const PlacedSamples r = placeSamples(sets, 0.02, BoundaryMode::Auto);
  ASSERT_TRUE(r.grid);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < r.keep.size(); ++i) {
    if (r.keep[i] == 0) {
      continue;
    }
    ++kept;
    EXPECT_EQ(r.count[i], truthAsRead(b, r, sets, i)) << "sample " << sets[i + 1U].index;
  }
  EXPECT_GE(r.boundariesMoved, 5U) << "the bench: boundaries off the line at the start";
  EXPECT_EQ(r.keep[0], 1) << "the first row";
  EXPECT_EQ(kept, 399U);
}

TEST(SampleBoundaries, ANodeWhoseClockEstimateIsStillEarlyAtItsFirstTicksGivesNoImpossibleCount) {
  // The node's instants come from can::WheelClock, the node's own estimate: the largest (last edge
  // time - receive time) of its counter frames so far. A frame's last edge is up to a pulse spacing
  // older than the frame, so after the first frames the estimate is milliseconds earlier than after
  // many, and the first ticks' boundaries go to the node's instants, off the line the log fits
  // wherever an edge lies between the two. At 611 rpm, P 18, Ts 0.02 s a sample holds 3.67 pulses:
  // every count a reader of the log sees is 3 or 4 (CI's fresh-clone run of VM test 14 decoded a
  // first row of 5 here). 40 runs: the edges' and the wheel's frames' phases against the ticks.
  int impossible = 0, wrong = 0, earlyStarts = 0;
  for (int run = 0; run < 40; ++run) {
    Bench b;
    b.clockOffsetUs = 1500000;  // wheel clock - node clock (the node's tick k at k Ts on its clock)
    b.firstEdgeUs = 137.0 * run;
    constexpr std::int64_t kFramePeriodUs = 10000, kLatencyUs = 150;
    b.makeEdges(b.clockOffsetUs + 402 * b.tsUs);  // as b.sets() makes them
    const std::vector<std::int64_t> edges = b.edges;
    WheelClock clock;
    std::int64_t nextFrameUs = b.clockOffsetUs + 3300 + 1777 * run % 10000;  // wheel clock: the wheel's frames
    bool primed = false;
    std::vector<std::int64_t> jitter(402, 0);
    std::vector<char> known(402, 0);
    for (int k = 1; k <= 401; ++k) {
      const std::int64_t tickNodeUs = k * b.tsUs;
      // the frames received by the tick (the first one only primes the node: fsw's onWheelCounter)
      for (; nextFrameUs - b.clockOffsetUs + kLatencyUs <= tickNodeUs; nextFrameUs += kFramePeriodUs) {
        const auto last = std::upper_bound(edges.begin(), edges.end(), nextFrameUs) - 1;
        if (primed) {
          clock.observe(Bench::wrap(*last), static_cast<std::uint64_t>(nextFrameUs - b.clockOffsetUs + kLatencyUs));
        }
        primed = true;
      }
      known[static_cast<std::size_t>(k)] = clock.known() ? 1 : 0;
      const std::int64_t truthUs = b.clockOffsetUs + k * b.tsUs;
      std::int64_t d =
          (static_cast<std::int64_t>(clock.toWheel(static_cast<std::uint64_t>(tickNodeUs))) - truthUs) & 0xFFFFFF;
      jitter[static_cast<std::size_t>(k)] = d >= 0x800000 ? d - 0x1000000 : d;
    }
    std::vector<SetBoundary> sets = b.sets(
        400, [](int) { return std::int64_t{500}; }, [&](int k) { return jitter[static_cast<std::size_t>(k)]; });
    for (int k = 1; k <= 400; ++k) {
      sets[static_cast<std::size_t>(k - 1)].hasInstant = known[static_cast<std::size_t>(k)] != 0;
    }
    const PlacedSamples r = placeSamples(sets, 0.02, BoundaryMode::Auto);
    ASSERT_TRUE(r.grid);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < r.keep.size(); ++i) {
      if (r.keep[i] == 0) {
        continue;
      }
      ++kept;
      const std::uint64_t k = sets[i + 1U].index;
      const std::int64_t asRead = truthAsRead(b, r, sets, i);
      impossible += r.count[i] == 3 || r.count[i] == 4 ? 0 : 1;
      wrong += r.count[i] == asRead ? 0 : 1;
      EXPECT_EQ(r.count[i], asRead) << "run " << run << ", sample " << k << " (count " << r.count[i] << ")";
    }
    EXPECT_GE(kept, 390U) << "run " << run;
    // the bench: the first tick's instant early by over a millisecond beyond the later ones'
    earlyStarts += jitter[1] - jitter[200] < -1000 ? 1 : 0;
  }
  EXPECT_GE(earlyStarts, 30) << "the bench";
  EXPECT_EQ(impossible, 0);
  EXPECT_EQ(wrong, 0);
}

TEST(SampleBoundaries, WithoutKnownCountsAtTheInstantsTheBoundariesAreAsReceived) {
  Bench b;
  auto stale = [](int) { return std::int64_t{700}; };
  auto exact = [](int) { return std::int64_t{0}; };
  std::vector<SetBoundary> sets = b.sets(50, stale, exact);
  for (SetBoundary& s : sets) {
    s.step = -128;  // a version-4 node that never knew the count at its instants
  }
  const PlacedSamples r = placeSamples(sets, 0.02, BoundaryMode::Auto);
  EXPECT_FALSE(r.grid);
  ASSERT_EQ(r.t.size(), 49U);
  EXPECT_NEAR(r.t[0], 2 * 0.02 - 700e-6, 1e-12);
  EXPECT_EQ(r.count[0], sets[1].count);
  const PlacedSamples asked = placeSamples(b.sets(50, stale, exact), 0.02, BoundaryMode::Received);
  EXPECT_FALSE(asked.grid) << "received when asked, even with the counts at the instants";
}
