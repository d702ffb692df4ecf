// The boundaries of decoded telemetry samples (can/sample_boundaries.hpp).
#include "rwtacho/can/sample_boundaries.hpp"

#include <algorithm>
#include <cmath>

namespace rwtacho::can {

namespace {

constexpr std::int64_t kClock = 1 << 24;  // the wheel clock's range on the bus, us
constexpr std::int32_t kStepUnknown = -128;
// a count log's reader (the analysis, docs/inputs.md) takes a time step above 1.5 Ts as a gap,
// and starts the sample after it Ts before its t
constexpr double kGapFactor = 1.5;
constexpr double kSameInstantUs = 0.5;  // two boundary moves this close are the same (whole us)

/// The received placement (version 3 and older, or asked for).
void placeReceived(const std::vector<SetBoundary>& sets, double ts, PlacedSamples& r) {
  double lastT = -1e300;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const SetBoundary& s = sets[i];
    if (!s.isRow) {
      continue;
    }
    const double tick = static_cast<double>(s.index) * ts;
    // the boundary before this count: the previous set's, whether or not that set became a row
    const bool beforeTimed = i > 0U && sets[i - 1U].timed && s.rawIndex - sets[i - 1U].rawIndex == 1U;
    const double at = s.timed ? tick + s.offsetUs * 1e-6 : tick;
    const double span = s.timed && beforeTimed ? ts + (s.offsetUs - sets[i - 1U].offsetUs) * 1e-6 : ts;
    r.boundariesTimed += s.timed ? 1U : 0U;
    r.t.push_back(at);
    r.count.push_back(s.count);
    if (span < 0.5 * ts || span > 1.5 * ts || at <= lastT) {
      r.keep.push_back(0);
      ++r.offPeriod;
      continue;
    }
    r.keep.push_back(1);
    lastT = at;
  }
}

/// Whether the set's instant is usable: the count there and both nearest edges known.
bool instantKnown(const SetBoundary& s) {
  return s.hasInstant && s.step != kStepUnknown && s.beforeUs != 0U && s.afterUs != 0U;
}

/// Whether the count at `delta` us from the node's instant is the count at the instant: the
/// nearest edges, stamped in whole us cut down, are strictly on either side (an edge stamped t
/// is before instant G when t < G). A saturated distance is "at least that far": the same test.
bool withinEdges(const SetBoundary& s, std::int64_t delta) {
  const std::int64_t before = static_cast<std::int64_t>(s.beforeUs) - 1;
  const std::int64_t after = static_cast<std::int64_t>(s.afterUs) - 1;
  return delta > -before && delta < after;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2U), v.end());
  return v[v.size() / 2U];
}

/// The grid placement (version 4).
void placeOnGrid(const std::vector<SetBoundary>& sets, double ts, PlacedSamples& r) {
  r.grid = true;
  const auto tsUs = static_cast<std::int64_t>(std::llround(ts * 1e6));
  // the node's instant against the tick, unwrapped around the first one's
  std::vector<std::int64_t> rel(sets.size(), 0);
  bool haveBase = false;
  std::int64_t base = 0;
  std::vector<double> x, y;  // the clock relation's points: tick (us), instant - tick (us)
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const SetBoundary& s = sets[i];
    if (!instantKnown(s)) {
      continue;
    }
    const std::int64_t tick = static_cast<std::int64_t>(s.index) * tsUs;
    std::int64_t raw = (static_cast<std::int64_t>(s.instantUs) - tick) % kClock;
    raw = raw < 0 ? raw + kClock : raw;
    if (!haveBase) {
      base = raw;
      haveBase = true;
    }
    std::int64_t d = raw - base;  // the signed step from the base, wrapped
    d = d < -kClock / 2 ? d + kClock : d >= kClock / 2 ? d - kClock : d;
    rel[i] = base + d;
    x.push_back(static_cast<double>(tick));
    y.push_back(static_cast<double>(rel[i]));
  }
  // the clock relation: instant = tick + a + b tick, a line through the medians of the two
  // halves of the log (robust against a node whose estimate jumped; b is the clocks' rate error)
  double a = x.empty() ? 0.0 : median(y), b = 0.0;
  const std::size_t h = x.size() / 2U;
  if (h >= 8U && x.back() > x.front()) {
    const std::vector<double> x1(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(h));
    const std::vector<double> x2(x.begin() + static_cast<std::ptrdiff_t>(h), x.end());
    const std::vector<double> y1(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(h));
    const std::vector<double> y2(y.begin() + static_cast<std::ptrdiff_t>(h), y.end());
    const double mx1 = median(x1), mx2 = median(x2), my1 = median(y1), my2 = median(y2);
    if (mx2 > mx1) {
      b = (my2 - my1) / (mx2 - mx1);
      a = my1 - b * mx1;
    }
  }
  r.lineA = a;
  r.lineB = b;
  r.clockOffsetUs = x.empty() ? 0.0 : a + b * x.front();
  r.clockRatePpm = b * 1e6;
  // each boundary: on the line when the line's instant lies strictly between the edges around the
  // node's instant; else at the node's instant itself, where the count is exact too (a boundary
  // moved by the node's clock estimate's error, rather than a gap: an analysis cannot carry its
  // trajectory across a gap's unknown count). Every instant strictly between those edges has the
  // same count: the shifts from the line in [lo, hi] (whole us) are all exact.
  std::vector<char> exact(sets.size(), 0);
  std::vector<double> shiftUs(sets.size(), 0.0);
  std::vector<std::int64_t> lo(sets.size(), 0), hi(sets.size(), 0);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const SetBoundary& s = sets[i];
    if (!instantKnown(s)) {
      continue;
    }
    const std::int64_t tick = static_cast<std::int64_t>(s.index) * tsUs;
    const std::int64_t delta = std::llround(a + b * static_cast<double>(tick)) - rel[i];
    exact[i] = 1;
    // withinEdges(s, delta + shift): -before < delta + shift < after
    lo[i] = -(static_cast<std::int64_t>(s.beforeUs) - 1) - delta + 1;
    hi[i] = static_cast<std::int64_t>(s.afterUs) - 1 - delta - 1;
    if (!withinEdges(s, delta)) {
      shiftUs[i] = static_cast<double>(-delta);
    }
    ++r.boundariesExact;
  }
  double lastT = -1e300;
  std::size_t lastKept = sets.size();  // the set of the last kept row (none yet)
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const SetBoundary& s = sets[i];
    if (!s.isRow) {
      continue;
    }
    const double tick = static_cast<double>(s.index) * ts;
    const bool before = i > 0U && s.rawIndex - sets[i - 1U].rawIndex == 1U && exact[i - 1U] != 0;
    // where a reader of the count log puts this row's start: at the previous row's t when that
    // row is the set before (the log is contiguous there), else (the first row, or after rows
    // left out: a gap) at t - Ts; the count must be the pulses from exactly there. After a gap
    // the set before ends no kept row, so both boundaries may take one shift both allow: the one
    // nearest the line (a node whose clock estimate slews keeps its rows after a gap)
    const bool contiguous = lastKept + 1U == i;
    if (!contiguous && before && exact[i] != 0 && shiftUs[i] != shiftUs[i - 1U]) {
      const std::int64_t from = std::max(lo[i], lo[i - 1U]), to = std::min(hi[i], hi[i - 1U]);
      if (from <= to) {
        const double common = static_cast<double>(from > 0 ? from : to < 0 ? to : 0);
        shiftUs[i - 1U] = shiftUs[i] = common;
      }
    }
    const double at = tick + shiftUs[i] * 1e-6;
    r.t.push_back(at);
    const std::int64_t c = s.count + (before ? s.step - sets[i - 1U].step : 0);
    const double span = before ? ts + (shiftUs[i] - shiftUs[i - 1U]) * 1e-6 : ts;
    const bool startAsRead = contiguous || std::fabs(span - ts) * 1e6 < kSameInstantUs;
    const bool gapAsRead = contiguous || at - lastT > kGapFactor * ts;
    if (exact[i] == 0 || !before || c < 0 || at <= lastT || span < 0.5 * ts || span > 1.5 * ts || !startAsRead ||
        !gapAsRead) {
      r.keep.push_back(0);
      r.count.push_back(s.count);
      ++r.offGrid;
      continue;
    }
    r.keep.push_back(1);
    r.count.push_back(c);
    r.countsCorrected += c != s.count ? 1U : 0U;
    lastT = at;
    lastKept = i;
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    r.boundariesMoved += exact[i] != 0 && shiftUs[i] != 0.0 ? 1U : 0U;
  }
}

}  // namespace

PlacedSamples placeSamples(const std::vector<SetBoundary>& sets, double tsSec, BoundaryMode mode) {
  PlacedSamples r;
  const bool grid = mode == BoundaryMode::Auto &&
                    std::any_of(sets.begin(), sets.end(), [](const SetBoundary& s) { return instantKnown(s); });
  if (grid) {
    placeOnGrid(sets, tsSec, r);
  } else {
    placeReceived(sets, tsSec, r);
  }
  return r;
}

}  // namespace rwtacho::can
