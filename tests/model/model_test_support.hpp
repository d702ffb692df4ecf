// Shared helpers for the model suite: a reproducible random source, geometry builders and the
// exact (integer nanodegree) decomposition of eq 1 that the property tests use as ground truth.
#pragma once

#include <cstdint>
#include <vector>

#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace rwtacho::model::test {

/// SplitMix64: the same sequence on every compiler and standard library (std::uniform_*
/// distributions are not specified bit-for-bit), so a failing case reproduces from its seed.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Uniform integer in [lo, hi].
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return unit() < p; }

 private:
  std::uint64_t state_;
};

inline PulseGeometry geometryFromOffsets(const std::vector<double>& offsetsDeg) {
  PulseGeometry g = PulseGeometry::ideal(1);
  const GeometryError err = PulseGeometry::withOffsets(offsetsDeg.data(), offsetsDeg.size(), g);
  (void)err;  // callers pass 1..kMaxPulses offsets
  return g;
}

/// Random misplacement |d_k| <= thetaE; a quarter of the pulses sit exactly at +-thetaE, the
/// worst case of Table 5.
inline std::vector<double> randomOffsets(Rng& rng, int pulsesPerRev, double thetaEDeg) {
  std::vector<double> d(static_cast<std::size_t>(pulsesPerRev));
  for (double& v : d) {
    if (rng.chance(0.25)) {
      v = rng.chance(0.5) ? thetaEDeg : -thetaEDeg;
    } else {
      v = rng.uniform(-thetaEDeg, thetaEDeg);
    }
  }
  return d;
}

/// Table 10 (Example 7): pulses at 1, 19, 41, 59, 81, ... deg, i.e. pulse k of P = 18 moved by
/// +1 deg for even k and -1 deg for odd k.
inline std::vector<double> table10Offsets() {
  std::vector<double> d(18);
  for (std::size_t k = 0; k < d.size(); ++k) {
    d[k] = (k % 2 == 0) ? 1.0 : -1.0;
  }
  return d;
}

/// Eq 1 decided exactly on the nanodegree grid: stepNdeg = N*(360/P) + phi_rem with N = P*N1+N2.
/// phi_rem is held multiplied by P (remTimesP, nanodegrees) so nothing is rounded for any P.
struct ExactDecomposition {
  std::int64_t nominal;  ///< N = P*N1 + N2
  std::int64_t n1;
  std::int64_t n2;
  std::int64_t remTimesP;  ///< P * phi_rem, nanodegrees, in [0, 360e9)
  double phiRemDeg(int pulsesPerRev) const {
    return static_cast<double>(remTimesP) / static_cast<double>(pulsesPerRev) / 1e9;
  }
};
inline ExactDecomposition exactDecompose(AngleNdeg stepNdeg, int pulsesPerRev) {
  const std::int64_t scaled = stepNdeg * pulsesPerRev;  // < 2^63 for steps below 4e16 / P ndeg
  const std::int64_t nominal = scaled / kNdegPerRev;
  return ExactDecomposition{nominal, nominal / pulsesPerRev, nominal % pulsesPerRev, scaled % kNdegPerRev};
}

/// The speed whose step forwardCounts() rounds to exactly stepNdeg (checked by the callers that
/// need it exact).
inline double rpmForStep(AngleNdeg stepNdeg, double tsSec) { return toDeg(stepNdeg) / (6.0 * tsSec); }

/// P values for which 360/P deg is a whole number of nanodegrees (so ideal pulses and their
/// ties are exact on the grid): the divisors of 360e9 = 2^11 3^2 5^10 in 8..64.
inline std::vector<int> gridExactPulseCounts() {
  std::vector<int> out;
  for (int p = 8; p <= 64; ++p) {
    if (kNdegPerRev % p == 0) {
      out.push_back(p);
    }
  }
  return out;
}

/// Nominal position k*360/P in nanodegrees (exact when P divides 360e9).
inline AngleNdeg nominalPulseNdeg(std::int64_t k, int pulsesPerRev) { return k * kNdegPerRev / pulsesPerRev; }

/// The pulses whose misplacement by up to thetaE can change the count of (phi0, phi1]: those
/// whose nominal position is within thetaE of either end (mod 360). Indices 0..P-1.
inline std::vector<int> pulsesNearEnds(AngleNdeg phi0, AngleNdeg phi1, int pulsesPerRev, AngleNdeg thetaE) {
  std::vector<int> out;
  for (int k = 0; k < pulsesPerRev; ++k) {
    const AngleNdeg p = nominalPulseNdeg(k, pulsesPerRev);
    for (AngleNdeg phi : {phi0, phi1}) {
      const AngleNdeg d = floorMod(phi - p + kNdegPerRev / 2, kNdegPerRev) - kNdegPerRev / 2;
      if (d >= -thetaE && d <= thetaE) {
        out.push_back(k);
        break;
      }
    }
  }
  return out;
}

/// Bit (c + 8) set for every count c in -8..55 that (phi0, phi1] shows when each pulse of
/// `moved` is placed at its nominal position -thetaE, +0 or +thetaE (all 3^|moved| patterns;
/// the other pulses stay ideal). Table 5's three columns, applied exhaustively.
inline std::uint64_t countsOverShiftPatterns(AngleNdeg phi0, AngleNdeg phi1, int pulsesPerRev, AngleNdeg thetaE,
                                             const std::vector<int>& moved) {
  std::size_t patterns = 1;
  for (std::size_t i = 0; i < moved.size(); ++i) {
    patterns *= 3;
  }
  std::uint64_t seen = 0;
  std::vector<double> offsets(static_cast<std::size_t>(pulsesPerRev), 0.0);
  for (std::size_t pat = 0; pat < patterns; ++pat) {
    std::size_t code = pat;
    for (int k : moved) {
      offsets[static_cast<std::size_t>(k)] = static_cast<double>(static_cast<int>(code % 3) - 1) * toDeg(thetaE);
      code /= 3;
    }
    const PulseGeometry g = geometryFromOffsets(offsets);
    const std::int64_t c = g.countBetween(phi0, phi1);
    seen |= std::uint64_t{1} << static_cast<unsigned>(c + 8);
  }
  return seen;
}
inline bool hasCount(std::uint64_t seen, std::int64_t c) {
  return c >= -8 && c < 56 && ((seen >> static_cast<unsigned>(c + 8)) & 1U) != 0;
}

}  // namespace rwtacho::model::test
