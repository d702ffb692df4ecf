// M/T method (include/rwtacho/core/mt_method.hpp).
#include "rwtacho/core/mt_method.hpp"

#include "rwtacho/core/wide_math.hpp"
#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

namespace {
constexpr std::uint64_t absDiffU(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; }
}  // namespace

EdgeAngle edgeAngle(const EdgeRecord& from, const EdgeRecord& to, std::uint32_t pulsesPerRev, std::uint64_t eQ16,
                    const PulsePositions* positions) {
  if (from.direction != to.direction || pulsesPerRev == 0U) {
    return EdgeAngle{false, 0U, 0U};
  }
  const std::int64_t dp = static_cast<std::int64_t>(to.pulseNo) - static_cast<std::int64_t>(from.pulseNo);
  if (dp == 0) {
    return EdgeAngle{false, 0U, 0U};
  }
  const bool forward = dp > 0;
  const std::uint64_t n = static_cast<std::uint64_t>(forward ? dp : -dp);
  std::int64_t angle = static_cast<std::int64_t>(n << fx::kFracBits);
  std::uint64_t err = (from.pulse == to.pulse) ? 0U : eQ16;  // whole revolutions cancel exactly
  if (positions != nullptr && positions->trusted(from.pulse) && positions->trusted(to.pulse)) {
    // forward the angle is (to + d_to) - (from + d_from); in reverse its mirror
    const std::int64_t corr = static_cast<std::int64_t>(positions->offsetQ16(to.pulse)) -
                              static_cast<std::int64_t>(positions->offsetQ16(from.pulse));
    angle += forward ? corr : -corr;
    const std::uint64_t learned =
        (from.pulse == to.pulse) ? 0U : positions->positionErrQ16(from.pulse) + positions->positionErrQ16(to.pulse);
    err = learned < err ? learned : err;
  }
  if (angle <= 0) {
    return EdgeAngle{false, 0U, 0U};
  }
  return EdgeAngle{true, static_cast<std::uint64_t>(angle), err};
}

SpeedEstimate mtEstimate(const EdgeTrack& track, const MtParams& p, const PulsePositions* positions) {
  const Boundary end = track.boundary(0U);
  const Boundary start = track.boundary(p.windowSamples);
  if (!end.valid || !start.valid || !end.hasLast) {
    return kNoEstimate;
  }
  const EdgeRecord& b = end.last;
  EdgeRecord a{};
  if (start.hasLast && start.last.direction == b.direction && start.last.pulseNo != b.pulseNo) {
    a = start.last;
  } else if (end.hasPrev) {
    a = end.prev;  // no edge inside the window: the last interval (T-method)
  } else {
    return kNoEstimate;
  }
  const EdgeAngle ang = edgeAngle(a, b, track.pulsesPerRev(), track.eQ16(), positions);
  if (!ang.valid) {
    return kNoEstimate;
  }
  const IntervalSpeed s = intervalSpeed(ang.angleQ16, ang.errQ16, b.timeTicks - a.timeTicks, p.period);
  if (!s.valid) {
    return kNoEstimate;
  }
  if (p.accelQ16 == 0U) {
    return SpeedEstimate{true, s.xQ16, s.uQ16, a.timeTicks, b.timeTicks, ang.errQ16};  // about the span
  }
  // about the window: drift from [t_a, t_b] to [t_{n-W}, t_n], a * offsets / Ts, rounded up
  const std::uint64_t offsets = absDiffU(start.tickTicks, a.timeTicks) + absDiffU(end.tickTicks, b.timeTicks);
  const std::uint64_t drift = wide::mulDivCeil(p.accelQ16 * PeriodTicks::kDen, offsets, p.period.num);
  return SpeedEstimate{true, s.xQ16, s.uQ16 + drift, start.tickTicks, end.tickTicks, ang.errQ16};
}

}  // namespace rwtacho::core
