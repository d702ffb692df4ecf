// Interval classification for pulse health (include/rwtacho/core/pulse_health.hpp).
#include "rwtacho/core/pulse_health.hpp"

#include "rwtacho/core/wide_math.hpp"
#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

namespace {
constexpr std::uint64_t kOne = fx::kOne;
}  // namespace

RatioLimits structuralLimits(std::uint64_t expectedRatioQ16, std::uint64_t eQ16, std::uint64_t marginQ16) {
  const std::uint64_t e = eQ16 >= kOne ? kOne - 1U : eQ16;
  const std::uint64_t m = marginQ16 > kOne ? kOne : marginQ16;
  const std::uint64_t r = expectedRatioQ16 > 4U * kOne ? 4U * kOne : expectedRatioQ16;
  // r (1-e) / ((1+e)(1+m)) and r (1+e)(1+m) / (1-e), Q16
  const std::uint64_t lo = wide::mulDivFloor(r * (kOne - e), kOne, (kOne + e) * (kOne + m));
  const std::uint64_t hi = wide::mulDivCeil(r * (kOne + e), kOne + m, (kOne - e) * kOne);
  return RatioLimits{lo, hi};
}

RatioLimits learnedLimits(std::uint64_t expectedRatioQ16, std::uint64_t marginQ16) {
  const std::uint64_t lo = wide::mulDivFloor(expectedRatioQ16, kOne, kOne + marginQ16);
  const std::uint64_t hi = wide::mulShrCeil(expectedRatioQ16, kOne + marginQ16, fx::kFracBits);
  return RatioLimits{lo, hi};
}

IntervalRatio intervalRatio(std::uint64_t dtTicks, std::uint64_t prevTicks) {
  if (prevTicks == 0U) {
    return IntervalRatio{false, 0U, 0U, 0U, 0U};
  }
  // each capture is floored to the timer tick: the true intervals are within one tick of the
  // measured ones, so a fault needs the ratio outside the limits for every such pair
  const std::uint64_t hi = wide::mulDivCeil(dtTicks + 1U, kOne, prevTicks > 1U ? prevTicks - 1U : 1U);
  const std::uint64_t lo = dtTicks > 1U ? wide::mulDivFloor(dtTicks - 1U, kOne, prevTicks + 1U) : 0U;
  return IntervalRatio{true, dtTicks, prevTicks, lo, hi};
}

IntervalVerdict classifyRatio(const IntervalRatio& r, RatioLimits structural, const RatioLimits* learned) {
  if (!r.known) {
    return IntervalVerdict{PulseFault::None, 0U};
  }
  if (r.hi < structural.loQ16) {
    return IntervalVerdict{PulseFault::Spurious, 0U};
  }
  if (r.lo > structural.hiQ16) {
    // n missing pulses make the interval about n + 1 gaps: round the ratio to the nearest whole
    const std::uint64_t ratio = wide::mulDivFloor(r.dtTicks, kOne, r.prevTicks);
    const std::uint64_t whole = (ratio + kOne / 2U) >> fx::kFracBits;
    const std::uint64_t missing = whole >= 2U ? whole - 1U : 1U;
    return IntervalVerdict{PulseFault::Missing,
                           missing > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(missing)};
  }
  if (learned != nullptr && (r.hi < learned->loQ16 || r.lo > learned->hiQ16)) {
    return IntervalVerdict{PulseFault::Moved, 0U};
  }
  return IntervalVerdict{PulseFault::None, 0U};
}

IntervalVerdict classifyInterval(std::uint64_t dtTicks, std::uint64_t prevTicks, RatioLimits structural,
                                 const RatioLimits* learned) {
  return classifyRatio(intervalRatio(dtTicks, prevTicks), structural, learned);
}

}  // namespace rwtacho::core
