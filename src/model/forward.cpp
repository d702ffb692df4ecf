// The exact forward model (include/rwtacho/model/forward.hpp).
#include "rwtacho/model/forward.hpp"

#include <algorithm>
#include <cmath>

namespace rwtacho::model {

AngleNdeg toNdeg(double deg) { return std::llround(deg * static_cast<double>(kNdegPerDeg)); }

double toDeg(AngleNdeg a) {
  // split to keep the full precision of large angles
  const std::int64_t whole = floorDiv(a, kNdegPerDeg);
  return static_cast<double>(whole) + static_cast<double>(a - whole * kNdegPerDeg) / static_cast<double>(kNdegPerDeg);
}

PulseGeometry PulseGeometry::ideal(int pulsesPerRev) {
  PulseGeometry g;
  const std::size_t n =
      std::min<std::size_t>(static_cast<std::size_t>(pulsesPerRev < 1 ? 1 : pulsesPerRev), kMaxPulses);
  g.count_ = n;
  for (std::size_t k = 0; k < n; ++k) {
    // k*360/P in exact integer arithmetic (rounded to the nanodegree grid)
    g.pos_[k] =
        (static_cast<AngleNdeg>(k) * kNdegPerRev * 2 + static_cast<AngleNdeg>(n)) / (2 * static_cast<AngleNdeg>(n));
  }
  return g;
}

GeometryError PulseGeometry::withPositions(const double* positionsDeg, std::size_t count, PulseGeometry& out) {
  if (count < 1) {
    return GeometryError::TooFewPulses;
  }
  if (count > kMaxPulses) {
    return GeometryError::TooManyPulses;
  }
  PulseGeometry g;
  g.count_ = count;
  for (std::size_t k = 0; k < count; ++k) {
    g.pos_[k] = floorMod(toNdeg(positionsDeg[k]), kNdegPerRev);
  }
  std::sort(g.pos_.begin(), g.pos_.begin() + static_cast<std::ptrdiff_t>(count));
  out = g;
  return GeometryError::Ok;
}

GeometryError PulseGeometry::withOffsets(const double* offsetsDeg, std::size_t count, PulseGeometry& out) {
  if (count < 1) {
    return GeometryError::TooFewPulses;
  }
  if (count > kMaxPulses) {
    return GeometryError::TooManyPulses;
  }
  const PulseGeometry base = ideal(static_cast<int>(count));
  PulseGeometry g;
  g.count_ = count;
  for (std::size_t k = 0; k < count; ++k) {
    g.pos_[k] = floorMod(base.pos_[k] + toNdeg(offsetsDeg[k]), kNdegPerRev);
  }
  std::sort(g.pos_.begin(), g.pos_.begin() + static_cast<std::ptrdiff_t>(count));
  out = g;
  return GeometryError::Ok;
}

std::int64_t PulseGeometry::cumulative(AngleNdeg phi) const {
  const std::int64_t rev = floorDiv(phi, kNdegPerRev);
  const AngleNdeg within = phi - rev * kNdegPerRev;
  const auto* end = pos_.data() + count_;
  const auto upto = std::upper_bound(pos_.data(), end, within) - pos_.data();
  return rev * static_cast<std::int64_t>(count_) + upto;
}

std::int64_t PulseGeometry::countBetween(AngleNdeg phi0, AngleNdeg phi1) const {
  // Reverse rotation is the mirror image in time of the forward rule: a pulse belongs to the
  // sample in whose interval (t_(n-1), t_n] it is crossed, so at angles phi1 <= p < phi0.
  // cumulative(x - 1) counts the pulses strictly below x on the integer grid.
  return phi1 >= phi0 ? cumulative(phi1) - cumulative(phi0) : cumulative(phi0 - 1) - cumulative(phi1 - 1);
}

AngleNdeg PulseGeometry::pulseAngle(std::int64_t j) const {
  const auto p = static_cast<std::int64_t>(count_);
  const std::int64_t rev = floorDiv(j, p);
  return rev * kNdegPerRev + pos_[static_cast<std::size_t>(j - rev * p)];
}

void forwardCounts(const PulseGeometry& geometry, double startDeg, double rpm, double tsSec, std::int64_t* out,
                   std::size_t samples) {
  const AngleNdeg start = toNdeg(startDeg);
  const AngleNdeg step = toNdeg(rpm * 6.0 * tsSec);
  for (std::size_t n = 1; n <= samples; ++n) {
    const AngleNdeg phi = start + static_cast<AngleNdeg>(n) * step;
    out[n - 1] = geometry.countBetween(start + static_cast<AngleNdeg>(n - 1) * step, phi);
  }
}

}  // namespace rwtacho::model
