// The exact forward model of the pulse count method: given pulse positions (ideal or misplaced),
// a start angle and a speed, the count in each sample under the half-open convention
// (a pulse at p is counted in sample n when phi(n-1) < p <= phi(n)).
//
// "Exact": angles are held as integers in nanodegrees (AngleNdeg), so the ties that the paper's
// tables are full of (a pulse exactly on a sample boundary, 600 rpm = one revolution per sample)
// are decided by the convention, never by rounding. A double in degrees converts with
// llround(deg * 1e9); the conversion error (<= 0.5 ndeg) is far below any physical tolerance.
// int64 nanodegrees span +-2.5e7 revolutions, a day at 10000 rpm.
//
// Allocation-free (fixed capacity), so it builds for targets as well as the host.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace rwtacho::model {

using AngleNdeg = std::int64_t;
inline constexpr AngleNdeg kNdegPerDeg = 1'000'000'000LL;
inline constexpr AngleNdeg kNdegPerRev = 360LL * kNdegPerDeg;
inline constexpr std::size_t kMaxPulses = 1024;

AngleNdeg toNdeg(double deg);
double toDeg(AngleNdeg a);

/// Floor division and modulo for angles (C++ `/` truncates toward zero).
inline std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
inline std::int64_t floorMod(std::int64_t a, std::int64_t b) { return a - floorDiv(a, b) * b; }

enum class GeometryError : std::uint8_t { Ok, TooFewPulses, TooManyPulses };

/// Pulse positions on the wheel, sorted within one revolution.
class PulseGeometry {
 public:
  /// Ideal tacho: P pulses at k*360/P.
  static PulseGeometry ideal(int pulsesPerRev);
  /// Pulse k at k*360/P + offsetsDeg[k] (the paper's misplacement). Any offset is accepted; the
  /// positions are reduced modulo 360 and sorted, so pulses may even swap order.
  static GeometryError withOffsets(const double* offsetsDeg, std::size_t count, PulseGeometry& out);
  /// Arbitrary positions in degrees (reduced modulo 360).
  static GeometryError withPositions(const double* positionsDeg, std::size_t count, PulseGeometry& out);

  int pulsesPerRev() const { return static_cast<int>(count_); }
  /// Sorted position i in [0, 360) nanodegrees.
  AngleNdeg sortedPosition(std::size_t i) const { return pos_[i]; }

  /// C(phi): the number of pulses at angles p + 360 r <= phi, counted from the pulses of
  /// revolution 0 onwards (C is a step function with steps at the pulse positions; only its
  /// differences are meaningful).
  std::int64_t cumulative(AngleNdeg phi) const;
  /// Pulses counted in (phi0, phi1] for a forward rotation, phi1 >= phi0 (half-open); for
  /// phi1 < phi0 (reverse rotation) the pulses in [phi1, phi0): the mirror image in time, so
  /// that either way a pulse belongs to the sample (t_(n-1), t_n] in which it is crossed. Always >= 0.
  std::int64_t countBetween(AngleNdeg phi0, AngleNdeg phi1) const;
  /// Angle of the j-th pulse in cumulative order: the smallest angle at which C reaches j + 1.
  AngleNdeg pulseAngle(std::int64_t j) const;

 private:
  std::array<AngleNdeg, kMaxPulses> pos_{};
  std::size_t count_ = 0;
};

/// Counts of `samples` consecutive samples at constant speed: sample n (1-based) counts the
/// pulses in (phi(n-1), phi(n)] with phi(n) = start + n * rpm*6*Ts. Writes out[0..samples-1].
/// The per-sample step is rounded to nanodegrees once, so phi(n) is exact in that grid.
void forwardCounts(const PulseGeometry& geometry, double startDeg, double rpm, double tsSec, std::int64_t* out,
                   std::size_t samples);

}  // namespace rwtacho::model
