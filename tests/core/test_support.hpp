// Shared helpers of the flight-core suite: a seeded generator and a healthy wheel built on the
// model's exact forward model (integer nanodegrees, PulseGeometry::countBetween).
//
// Everything is reproducible: each property test names its seed, and the generator is
// SplitMix64 with our own range reduction (std::uniform_int_distribution is not the same on
// every standard library, and this suite also runs on targets).
#pragma once

#include <cstdint>

#include "rwtacho/model/fixed_point.hpp"
#include "rwtacho/model/forward.hpp"

namespace rwtacho::testing {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    s_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = s_;
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  /// Uniform in [lo, hi] (inclusive); the modulo bias is below 2^-40 for the ranges used here.
  std::uint64_t uniform(std::uint64_t lo, std::uint64_t hi) { return lo + next() % (hi - lo + 1U); }
  std::int64_t uniformSigned(std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(std::uint32_t percent) { return uniform(0U, 99U) < percent; }

 private:
  std::uint64_t s_;
};

inline constexpr std::int64_t kNdegPerRev = model::kNdegPerRev;  // 360e9

/// floor(a / b) for b > 0.
inline std::int64_t floorDivPos(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

/// The true band of a sample, computed from the exact angle it turned (not from the core):
/// with k*x = dPhi * P / 360e9 (eq 9 over the sample) and e in Q16 spacings,
/// lo = floor(k x - e), hi = ceil(k x + e) (model::countBand), lo clamped at 0.
struct TrueBand {
  std::int64_t lo;
  std::int64_t hi;
};
inline TrueBand trueBand(std::int64_t dPhiNdeg, std::uint32_t pulsesPerRev, std::uint64_t eQ16) {
  const std::int64_t num = dPhiNdeg * static_cast<std::int64_t>(pulsesPerRev);  // < 2^63 for the ranges used
  const std::int64_t q = num / kNdegPerRev;
  const std::int64_t r = num % kNdegPerRev;                                    // 0 <= r < 360e9
  const std::int64_t d = kNdegPerRev * static_cast<std::int64_t>(fx::kOne);    // 2.36e16
  const std::int64_t eScaled = static_cast<std::int64_t>(eQ16) * kNdegPerRev;  // < 2^63 for e < 2^17
  const std::int64_t rScaled = r * static_cast<std::int64_t>(fx::kOne);
  const std::int64_t hi = q + floorDivPos(rScaled + eScaled + d - 1, d);
  const std::int64_t lo = q + floorDivPos(rScaled - eScaled, d);
  return TrueBand{lo < 0 ? 0 : lo, hi};
}

/// ceil(v / 65536) of a Q16 value.
inline std::uint64_t ceilQ16(std::uint64_t v) { return (v + fx::kFracMask) >> fx::kFracBits; }

/// A wheel with misplaced pulses turning with piecewise-constant acceleration: in each period
/// the acceleration is constant, so the angle is continuous and its rate never jumps. All in
/// integer nanodegrees; one "period" is one sampling period Ts.
class Wheel {
 public:
  /// `offsetsNdeg[k]` moves pulse k from k*360/P; `startNdeg` is phi(0).
  Wheel(std::uint32_t pulsesPerRev, const std::int64_t* offsetsNdeg, std::int64_t startNdeg,
        std::int64_t rateNdegPerPeriod)
      : phi_(startNdeg), rate_(rateNdegPerPeriod) {
    double offsetsDeg[model::kMaxPulses] = {};
    for (std::uint32_t k = 0U; k < pulsesPerRev; ++k) {
      // n ndeg as a double n/1e9 converts back exactly (llround in toNdeg)
      offsetsDeg[k] = static_cast<double>(offsetsNdeg[k]) / 1e9;
    }
    (void)model::PulseGeometry::withOffsets(offsetsDeg, pulsesPerRev, geometry_);
    start_ = geometry_.cumulative(phi_);
  }

  /// Turns one period with acceleration `accelNdeg` (ndeg/period^2, even, the rate stays >= 0
  /// when the caller clamps it with clampAccel). Returns the pulses counted in that period.
  std::int64_t turn(std::int64_t accelNdeg) {
    const std::int64_t step = rate_ + accelNdeg / 2;
    const std::int64_t before = geometry_.cumulative(phi_);
    phi_ += step;
    rate_ += accelNdeg;
    return geometry_.cumulative(phi_) - before;
  }
  /// The acceleration limited so that the rate stays within [0, maxRate].
  std::int64_t clampAccel(std::int64_t accelNdeg, std::int64_t maxRate) const {
    if (rate_ + accelNdeg < 0) {
      accelNdeg = -rate_;
    }
    if (rate_ + accelNdeg > maxRate) {
      accelNdeg = maxRate - rate_;
    }
    return accelNdeg - (accelNdeg % 2);  // even: the half-step is exact
  }

  std::int64_t phi() const { return phi_; }
  std::int64_t rate() const { return rate_; }
  /// Edges since construction (what a 2^64 counter would read).
  std::int64_t edges() const { return geometry_.cumulative(phi_) - start_; }
  const model::PulseGeometry& geometry() const { return geometry_; }

 private:
  model::PulseGeometry geometry_;
  std::int64_t phi_;
  std::int64_t rate_;
  std::int64_t start_ = 0;
};

/// rpm -> nanodegrees per sampling period: rpm * 6 deg/s * Ts.
inline std::int64_t ndegPerPeriod(std::uint64_t rpm, std::uint32_t samplePeriodUs) {
  return static_cast<std::int64_t>(rpm * 6U * samplePeriodUs * 1000U);
}
/// rpm/s -> nanodegrees per period^2: alpha * 6 deg/s^2 * Ts^2, rounded down to even.
inline std::int64_t ndegPerPeriodSq(std::uint64_t rpmPerSec, std::uint32_t samplePeriodUs) {
  const std::uint64_t v = rpmPerSec * 6U * std::uint64_t{samplePeriodUs} * samplePeriodUs / 1000U;
  return static_cast<std::int64_t>(v - (v % 2U));
}

/// Random offsets with |d_k| <= thetaE - 1 ndeg (the ideal positions themselves are rounded to
/// the nanodegree, by at most 0.5 ndeg).
inline void randomOffsets(Rng& rng, std::uint32_t pulsesPerRev, std::uint32_t thetaEMilliDeg, std::int64_t* out) {
  const std::int64_t maxOff = static_cast<std::int64_t>(thetaEMilliDeg) * 1'000'000 - 1;
  for (std::uint32_t k = 0U; k < pulsesPerRev; ++k) {
    if (maxOff <= 0) {
      out[k] = 0;
    } else if (rng.chance(30U)) {
      out[k] = rng.chance(50U) ? maxOff : -maxOff;  // extremes are where the band is tight
    } else {
      out[k] = rng.uniformSigned(-maxOff, maxOff);
    }
  }
}

}  // namespace rwtacho::testing
