// The pulse count method and its non-uniformity model: every equation of
//   J.-W. Son, "Tacho Pulse Non-uniformity Effects on Pulse Count Method",
//   J. Korean Soc. Aeronaut. Space Sci. 49(4), 301-309 (2021)
// lives here, once, with its equation or table number beside it. The monitor (flight core), the
// simulator and the analysis tool all call these functions; nothing else restates them.
//
// Two forms sit side by side:
//   namespace rwtacho::model      double precision, for host tools and targets with an FPU;
//   namespace rwtacho::model::fixed integer twins (Q16, fixed_point.hpp) for the flight core.
// The flight core is compiled with -mgeneral-regs-only (x86-64, AArch64, Arm) and with
// RWTACHO_MODEL_INTEGER_ONLY defined, which leaves the double forms (and <cmath>) out: only the
// integer twins can reach its object code.
//
// Conventions (checked against the paper's tables, see ../shared/paper/SUMMARY.md):
//   angles in degrees, speeds in rpm, Ts in seconds; pulse positions k*360/P (+ misplacement);
//   a pulse at angle p is counted in sample n when the wheel angle passes it inside the half-open
//   interval (phi(n-1), phi(n)]; phi(0) = 0 unless a start angle is given.
#pragma once

#if !defined(RWTACHO_MODEL_INTEGER_ONLY)
#include <cmath>
#endif
#include <cstdint>

#include "rwtacho/model/fixed_point.hpp"
#include "rwtacho/model/narrow_div.hpp"

#if !defined(RWTACHO_MODEL_INTEGER_ONLY)
namespace rwtacho::model {

inline constexpr double kDegPerRev = 360.0;

// ---------------------------------------------------------------------------------------------
// Table 1: the basic quantities
// ---------------------------------------------------------------------------------------------

/// Pulse spacing 360/P in degrees.
inline double pulseSpacingDeg(int pulsesPerRev) { return kDegPerRev / pulsesPerRev; }

/// Angle turned in one sample, w_real * 360/60 * Ts (left side of eq 1), degrees.
inline double degPerSample(double rpm, double tsSec) { return rpm * 6.0 * tsSec; }

/// w_M = 60 mcnt / (P Ts): speed measured from `counts` pulses in one sample (Table 1), rpm.
inline double measuredRpm(double counts, int pulsesPerRev, double tsSec) {
  return 60.0 * counts / (pulsesPerRev * tsSec);
}

/// w_M,1CNT = 60 / (P Ts): the speed of one count (Table 1), which is also the resolution of the
/// pulse count method (eq 11). 33.33 rpm for P = 18, Ts = 0.1 s.
inline double oneCountRpm(int pulsesPerRev, double tsSec) { return 60.0 / (pulsesPerRev * tsSec); }

// ---------------------------------------------------------------------------------------------
// Section 2.1: ideal tacho
// ---------------------------------------------------------------------------------------------

/// eq 1: w_real*6*Ts = N1*360 + N2*360/P + phi_rem, 0 <= phi_rem < 360/P.
struct Decomposition {
  std::int64_t n1;   ///< whole revolutions in one sample
  std::int64_t n2;   ///< whole pulse spacings in the remaining part of a revolution
  double phiRemDeg;  ///< the rest, 0 <= phi_rem < 360/P, degrees
  /// N = P*N1 + N2: the smaller of the two ideal counts (eq 6).
  std::int64_t nominalCount(int pulsesPerRev) const { return pulsesPerRev * n1 + n2; }
};

/// eq 1. `snapRel` treats phi_rem within snapRel*360/P of 360/P as 0 of the next spacing, so
/// that 100/3 rpm at P = 18, Ts = 0.1 s decomposes to N2 = 1, phi_rem = 0 as in Table 3.
Decomposition decompose(double rpm, int pulsesPerRev, double tsSec, double snapRel = 1e-9);

/// eq 2: phi_ref(n) = mod(w_real*6*Ts*n + phi0, 360), degrees.
inline double phiRefDeg(double rpm, double tsSec, std::int64_t n, double phi0Deg = 0.0) {
  const double a = std::fmod(degPerSample(rpm, tsSec) * static_cast<double>(n) + phi0Deg, kDegPerRev);
  return a < 0.0 ? a + kDegPerRev : a;
}

/// eq 3: theta_s, the angle from the last pulse position passed at sample n-1 to phi_ref(n-1).
inline double thetaStartDeg(double phiPrevDeg, int pulsesPerRev) {
  const double s = pulseSpacingDeg(pulsesPerRev);
  const double a = std::fmod(phiPrevDeg, s);
  return a < 0.0 ? a + s : a;
}

/// eq 5: theta_f = theta_s + phi_rem.
inline double thetaFinishDeg(double thetaSDeg, double phiRemDeg) { return thetaSDeg + phiRemDeg; }

/// eq 7: f(phi_rem, n) = mod(phi_rem*(n-1), 360/P) + phi_rem - 360/P (start at phi(0) = 0).
inline double switchingFunction(double phiRemDeg, std::int64_t n, int pulsesPerRev) {
  const double s = pulseSpacingDeg(pulsesPerRev);
  return std::fmod(phiRemDeg * static_cast<double>(n - 1), s) + phiRemDeg - s;
}

/// eq 6: mcnt = PN1+N2 if f < 0, PN1+N2+1 if f >= 0 (ideal tacho, phi(0) = 0). f = 0 (a pulse
/// exactly on phi(n)) is decided within 1e-9 of a spacing, like decompose's snapRel, so an rpm one
/// ulp off a tie speed (50 rpm as 30/(6*0.1)) still counts Table 2's 1, 2, 1, 2.
std::int64_t idealCount(double rpm, int pulsesPerRev, double tsSec, std::int64_t n);

/// eq 8: fraction of samples that count PN1+N2+1, phi_rem / (360/P).
inline double fractionOfNPlus1(double phiRemDeg, int pulsesPerRev) { return phiRemDeg / pulseSpacingDeg(pulsesPerRev); }

/// eq 9: mcnt_exact = w_real P Ts / 60 = PN1 + N2 + P phi_rem / 360 (a real number of counts).
inline double mcntExact(double rpm, int pulsesPerRev, double tsSec) { return rpm * pulsesPerRev * tsSec / 60.0; }

/// eq 10: PN1+N2 <= mcnt_exact <= PN1+N2+1, as the pair (N, N+1).
struct CountRange {
  std::int64_t lo;
  std::int64_t hi;
  bool contains(std::int64_t c) const { return c >= lo && c <= hi; }
};
CountRange idealCountRange(double rpm, int pulsesPerRev, double tsSec);

/// eq 11: the speed at which phi_rem reaches 360/P, 60/(P Ts) rpm (equal to oneCountRpm).
inline double resolutionRpm(int pulsesPerRev, double tsSec) { return oneCountRpm(pulsesPerRev, tsSec); }

/// A speed interval in rpm.
struct SpeedBounds {
  double lo;
  double hi;
  bool contains(double rpm) const { return rpm >= lo && rpm <= hi; }
};

/// eq 12: w_M - w_M,1CNT <= w_real <= w_M + w_M,1CNT (ideal tacho, one count).
SpeedBounds speedBoundsIdeal(double measuredRpmValue, int pulsesPerRev, double tsSec);

/// eqs 14-15: the phi_rem values an average over Navg samples resolves exactly,
/// phi_rem = k/Navg * 360/P, k = 1..Navg.
inline double resolvablePhiRemDeg(int k, int nAvg, int pulsesPerRev) {
  return static_cast<double>(k) / nAvg * pulseSpacingDeg(pulsesPerRev);
}

/// eq 16: speed resolution of an Navg moving average, (1/Navg) * 60/(P Ts) rpm.
inline double averageResolutionRpm(int pulsesPerRev, double tsSec, int nAvg) {
  return oneCountRpm(pulsesPerRev, tsSec) / nAvg;
}

/// eqs 14-15 inverted: the smallest Navg (<= maxAvg) whose average of the ideal counts equals
/// mcnt_exact, i.e. phi_rem/(360/P) = k/Navg. 50 rpm -> 2, 35 or 65 rpm -> 20 (P = 18,
/// Ts = 0.1 s). Returns 0 if none up to maxAvg.
int samplesToResolve(double rpm, int pulsesPerRev, double tsSec, int maxAvg, double tolRel = 1e-9);

// ---------------------------------------------------------------------------------------------
// Section 2.2: non-uniform tacho (each pulse misplaced by at most theta_e)
// ---------------------------------------------------------------------------------------------

/// eq 17: region of the start angle, from theta_s (eq 3).
enum class StartRegion : std::uint8_t { S1, S2, S3 };
/// eqs 18-19: region of the end angle, from theta_f = theta_s + phi_rem (eq 5).
enum class FinishRegion : std::uint8_t { F1, F2, F3, F4, F5, F6 };

/// eq 17. S1: 0 <= theta_s <= theta_e; S2: theta_e < theta_s < 360/P - theta_e;
/// S3: 360/P - theta_e <= theta_s < 360/P.
StartRegion classifyStart(double thetaSDeg, int pulsesPerRev, double thetaEDeg);
/// eqs 18-19, the same three sub-regions in the first (F1-F3) and second (F4-F6) spacing after
/// the start spacing; theta_f in [0, 2*360/P).
FinishRegion classifyFinish(double thetaFDeg, int pulsesPerRev, double thetaEDeg);

/// A set of count changes relative to PN1+N2, as bits: bit (change + 1) for change -1..+2.
struct ChangeSet {
  std::uint8_t bits;
  static constexpr int kMin = -1;
  static constexpr int kMax = 2;
  bool has(int change) const { return change >= kMin && change <= kMax && ((bits >> (change + 1)) & 1U) != 0; }
  bool empty() const { return bits == 0; }
  static ChangeSet of(int change) { return ChangeSet{static_cast<std::uint8_t>(1U << (change + 1))}; }
  ChangeSet operator|(ChangeSet o) const { return ChangeSet{static_cast<std::uint8_t>(bits | o.bits)}; }
  friend bool operator==(ChangeSet a, ChangeSet b) { return a.bits == b.bits; }
};

/// Table 4: ideal count (relative to PN1+N2) for a start/finish region pair; an empty set for
/// the pairs the paper excludes as impossible (S2-F1, S3-F1, S3-F2, S1-F5, S1-F6, S2-F6).
ChangeSet table4IdealChange(StartRegion s, FinishRegion f);

/// Which way the pulse nearest a region is misplaced (Table 5 columns).
enum class Shift : std::uint8_t { Minus, None, Plus };

/// Table 5, start side: change of the count caused by the pulse at the start of the interval.
int table5StartChange(StartRegion s, Shift shift);
/// Table 5, finish side: count relative to PN1+N2 contributed by the finish of the interval
/// (includes Table 4's +1 of F4-F6).
int table5FinishChange(FinishRegion f, Shift shift);

/// Table 6: the counts (relative to PN1+N2) possible for a region pair with misplaced pulses,
/// the sums of the Table 5 start and finish changes; empty for the impossible pairs.
ChangeSet table6Changes(StartRegion s, FinishRegion f);

/// Table 8: the phi_rem interval where a region pair can produce an anomaly (-1 or +2).
/// Computed from eqs 17-19 by interval arithmetic, theta_f - theta_s = phi_rem; `valid` is false
/// when the pair cannot produce that anomaly.
struct PhiRemRange {
  bool valid;
  double loDeg;
  double hiDeg;
};
PhiRemRange table8AnomalyRange(StartRegion s, FinishRegion f, int anomaly, int pulsesPerRev, double thetaEDeg);

/// eq 20: PN1+N2-1 <= mcnt <= PN1+N2+2 (valid when theta_e <= 180/P, see countBand).
CountRange nonuniformCountRange(double rpm, int pulsesPerRev, double tsSec);

/// eq 21: w_M - 3 w_M,1CNT <= w_real <= w_M + 3 w_M,1CNT (the coarse non-uniform bound).
SpeedBounds speedBoundsNonuniformCoarse(double measuredRpmValue, int pulsesPerRev, double tsSec);

/// eq 31: w_e = (60/360) * 2 theta_e / Ts, the speed error added by misplacement, rpm.
inline double misplacementSpeedErrorRpm(double thetaEDeg, double tsSec) {
  return (60.0 / kDegPerRev) * 2.0 * thetaEDeg / tsSec;
}

/// eq 22 / eq 26: the speed intervals in which the -1 and +2 anomalies can occur, for a true
/// speed with nominal count N = PN1+N2: [w_M,N, w_M,N + w_e] and [w_M,N+1 - w_e, w_M,N+1].
SpeedBounds minusOneSpeedRange(std::int64_t nominal, int pulsesPerRev, double tsSec, double thetaEDeg);
SpeedBounds plusTwoSpeedRange(std::int64_t nominal, int pulsesPerRev, double tsSec, double thetaEDeg);

/// eq 23 and eq 27 (corrected, SUMMARY.md): the measured speed of PN1+N2-1 and PN1+N2+2 counts.
inline double speedOfCountRpm(std::int64_t counts, int pulsesPerRev, double tsSec) {
  return measuredRpm(static_cast<double>(counts), pulsesPerRev, tsSec);
}

/// eq 25 / eq 29: the error band of w_real - w_M in the two anomaly cases,
/// [w_M,1CNT, w_M,1CNT + w_e] and [-w_M,1CNT - w_e, -w_M,1CNT].
SpeedBounds minusOneErrorBand(int pulsesPerRev, double tsSec, double thetaEDeg);
SpeedBounds plusTwoErrorBand(int pulsesPerRev, double tsSec, double thetaEDeg);

/// eq 30 (missing from the paper's text, restored in SUMMARY.md): the combined refined bound
/// |w_real - w_M| <= w_M,1CNT + w_e. Example 6: mcnt = 2, theta_e = 1 deg -> 30 .. 103.33 rpm.
SpeedBounds speedBoundsNonuniform(double measuredRpmValue, int pulsesPerRev, double tsSec, double thetaEDeg);

// ---------------------------------------------------------------------------------------------
// Section 2.3: moving average over a full revolution
// ---------------------------------------------------------------------------------------------

/// eq 32: |phi_ref(n+Navg) - phi_ref(n)| >= 360, the smallest Navg that cancels misplacement,
/// ceil(360 / (w*6*Ts)). 33.33 rpm, Ts = 0.1 s -> 18 samples. Returns 0 for w = 0 (never).
std::int64_t samplesForFullRevolution(double rpm, double tsSec);

// ---------------------------------------------------------------------------------------------
// Beyond the paper: the general count band (derived and property-tested in tests/model)
// ---------------------------------------------------------------------------------------------
//
// With pulses at k*360/P + d_k, |d_k| <= theta_e, the pulses counted in an interval of angular
// length L = x*(360/P) (x = mcnt_exact, eq 9) all lie in an interval of length L + 2 theta_e and
// include every nominal position farther than theta_e inside the ends. So with
//   e = 2 theta_e / (360/P)   (the misplacement in pulse spacings; e = 0.1 for theta_e = 1 deg, P = 18)
// every count satisfies   floor(x - e) <= mcnt <= ceil(x + e).
// Precondition for eq 20: theta_e <= 180/P (e <= 1). Then floor(x-e) >= N-1 and ceil(x+e) <= N+2,
// the -1 case needs phi_rem < 2 theta_e and the +2 case phi_rem > 360/P - 2 theta_e (Table 8).
// Beyond it (theta_e > 180/P) neighbouring pulses can swap order, the regions S1 and S3 of
// eq 17 overlap, and counts N-2 and N+3 become possible: the band widens to
// floor(x-e) .. ceil(x+e), which this function returns for any theta_e.
/// e = 2 theta_e P / 360, the misplacement in units of one pulse spacing.
inline double misplacementInSpacings(double thetaEDeg, int pulsesPerRev) {
  return 2.0 * thetaEDeg / pulseSpacingDeg(pulsesPerRev);
}
/// The largest theta_e for which eq 20 (N-1..N+2) holds: 180/P degrees.
inline double maxThetaEForEq20Deg(int pulsesPerRev) { return 0.5 * pulseSpacingDeg(pulsesPerRev); }
/// floor(x - e) .. ceil(x + e), clamped at 0 (x = mcnt_exact, e = misplacementInSpacings).
CountRange countBand(double mcntExactValue, double eSpacings);

}  // namespace rwtacho::model
#endif  // !RWTACHO_MODEL_INTEGER_ONLY

// =============================================================================================
// Integer twins for the flight core. Units are in the names; all arithmetic is integer and each
// intermediate's worst case is static_asserted against its type.
// =============================================================================================
namespace rwtacho::model::fixed {

/// Limits the integer forms are proven for (the flight core's config checks against these).
inline constexpr std::uint32_t kMaxPulsesPerRev = 256U;
inline constexpr std::uint32_t kMinSamplePeriodUs = 1'000U;      // 1 ms
inline constexpr std::uint32_t kMaxSamplePeriodUs = 2'000'000U;  // 2 s
inline constexpr std::uint64_t kMicrosPerMinute = 60'000'000ULL;

// rpm.raw (< 2^31) * P (<= 2^8) * Ts_us (< 2^21) must fit in 64 bits.
static_assert((std::uint64_t{1} << 31) * kMaxPulsesPerRev <= (UINT64_MAX / kMaxSamplePeriodUs),
              "eq 9 intermediate overflows 64 bits");

/// eq 9: mcnt_exact = |w| P Ts / 60 in Q16 counts, rounded down. 50 rpm, P 18, 0.1 s -> 1.5.
inline fx::CountQ16 mcntExactQ16(fx::RpmQ16 rpm, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs) {
  const std::int64_t r = rpm.raw;
  const auto mag = static_cast<std::uint64_t>(r < 0 ? -r : r);
  const std::uint64_t q = (mag * pulsesPerRev * samplePeriodUs) / kMicrosPerMinute;
  return fx::CountQ16{q > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(q)};
}

/// eq 9 as mcntExactQ16, in a 64-bit Q16 that never saturates: up to 32 767 rpm at P 256,
/// Ts 2 s, 279 611.73 counts (the 32-bit CountQ16 tops out at 65 535.99). Rounded down.
inline std::uint64_t mcntExactQ16Wide(fx::RpmQ16 rpm, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs) {
  const std::int64_t r = rpm.raw;
  const auto mag = static_cast<std::uint64_t>(r < 0 ? -r : r);
  return (mag * pulsesPerRev * samplePeriodUs) / kMicrosPerMinute;
}

/// eq 1 on a Q16 count: N = P*N1 + N2 is the integer part, phi_rem/(360/P) the fraction.
inline std::uint32_t nominalCount(fx::CountQ16 x) { return x.floorInt(); }

/// Table 1 (w_M) and eq 16: the speed of `sumCounts` pulses counted over `periods` sampling
/// periods, 60 * sum / (periods * P * Ts) in Q16 rpm, rounded down (exact floor), saturated at
/// the Q16 maximum. One 64-bit division while sum * 60e6 * 2^16 fits in 64 bits (sum below
/// 4.69e6 counts), else two (task context only, never on the ISR path).
inline constexpr std::uint64_t kMaxSumCounts = std::uint64_t{1} << 31;
inline constexpr std::uint32_t kMaxPeriodsInSum = 1U << 16;
static_assert(kMaxSumCounts * kMicrosPerMinute < (std::uint64_t{1} << 63), "eq 16 numerator overflows");
static_assert(std::uint64_t{kMaxPeriodsInSum} * kMaxPulsesPerRev * kMaxSamplePeriodUs < (std::uint64_t{1} << 47),
              "eq 16 denominator: remainder << 16 must fit in 64 bits");
inline fx::RpmQ16 speedFromCountsQ16(std::uint64_t sumCounts, std::uint32_t periods, std::uint32_t pulsesPerRev,
                                     std::uint32_t samplePeriodUs) {
  if (periods == 0U || pulsesPerRev == 0U || samplePeriodUs == 0U) {
    return fx::RpmQ16{0};
  }
  const std::uint64_t sum = (sumCounts > kMaxSumCounts) ? kMaxSumCounts : sumCounts;
  const std::uint64_t num = sum * kMicrosPerMinute;
  const std::uint64_t den = std::uint64_t{periods} * pulsesPerRev * samplePeriodUs;
  if (num < (std::uint64_t{1} << (64U - fx::kFracBits))) {
    // floor(num 2^16 / den) = (whole << 16) | frac of the two divisions below, exactly: with
    // num = whole den + rem, it is whole 2^16 + floor(rem 2^16 / den), and rem < den.
    const std::uint64_t q = fx::divU64(num << fx::kFracBits, den);
    if ((q >> fx::kFracBits) > static_cast<std::uint64_t>(INT32_MAX >> fx::kFracBits)) {
      return fx::RpmQ16{fx::kRpmQ16Max};
    }
    return fx::RpmQ16{static_cast<std::int32_t>(q)};
  }
  const std::uint64_t whole = num / den;
  if (whole > static_cast<std::uint64_t>(INT32_MAX >> fx::kFracBits)) {
    return fx::RpmQ16{fx::kRpmQ16Max};
  }
  const std::uint64_t frac = ((num % den) << fx::kFracBits) / den;
  return fx::RpmQ16{static_cast<std::int32_t>((whole << fx::kFracBits) | frac)};
}

/// Table 1 / eq 11: w_M,1CNT = 60/(P Ts) in Q16 rpm, rounded up (it is used as a bound).
inline fx::RpmQ16 oneCountRpmQ16(std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs) {
  if (pulsesPerRev == 0U || samplePeriodUs == 0U) {
    return fx::RpmQ16{fx::kRpmQ16Max};
  }
  const std::uint64_t num = kMicrosPerMinute << fx::kFracBits;
  const std::uint64_t den = std::uint64_t{pulsesPerRev} * samplePeriodUs;
  const std::uint64_t q = (num + den - 1U) / den;
  return fx::RpmQ16{q > static_cast<std::uint64_t>(INT32_MAX) ? fx::kRpmQ16Max : static_cast<std::int32_t>(q)};
}

/// e = 2 theta_e P / 360 in Q16 spacings, rounded up (a bound). theta_e in millidegrees.
/// theta_e = 1000 mdeg, P = 18 -> 0.1 spacing (raw 6554).
inline std::uint64_t misplacementQ16(std::uint32_t thetaEMilliDeg, std::uint32_t pulsesPerRev) {
  const std::uint64_t num = (std::uint64_t{2} * thetaEMilliDeg * pulsesPerRev) << fx::kFracBits;
  return (num + 359'999U) / 360'000U;
}

/// eq 31: w_e = (60/360) 2 theta_e / Ts = theta_e / (3 Ts), Q16 rpm, rounded up.
/// 1000 mdeg, 100000 us -> 3.333 rpm.
inline fx::RpmQ16 misplacementSpeedErrorQ16(std::uint32_t thetaEMilliDeg, std::uint32_t samplePeriodUs) {
  if (samplePeriodUs == 0U) {
    return fx::RpmQ16{fx::kRpmQ16Max};
  }
  const std::uint64_t num = (std::uint64_t{thetaEMilliDeg} * 1000U) << fx::kFracBits;
  const std::uint64_t den = std::uint64_t{3} * samplePeriodUs;
  const std::uint64_t q = (num + den - 1U) / den;
  return fx::RpmQ16{q > static_cast<std::uint64_t>(INT32_MAX) ? fx::kRpmQ16Max : static_cast<std::int32_t>(q)};
}

/// The count band (eq 20 generalised, see model::countBand) around an uncertain expected count:
/// the true mcnt_exact lies in x +- u (Q16 counts) and pulses are misplaced by e (Q16 spacings).
/// Returns floor(x - u - e) .. ceil(x + u + e), lo clamped at 0, hi saturated at UINT32_MAX.
struct CountBandU32 {
  std::uint32_t lo;
  std::uint32_t hi;
};
inline CountBandU32 countBandQ16(std::uint64_t xQ16, std::uint64_t uQ16, std::uint64_t eQ16) {
  constexpr std::uint64_t kLimit = std::uint64_t{1} << 62;  // keeps the sums below from wrapping
  const std::uint64_t x = xQ16 > kLimit ? kLimit : xQ16;
  const std::uint64_t w = (uQ16 > kLimit ? kLimit : uQ16) + (eQ16 > kLimit ? kLimit : eQ16);
  const std::uint64_t lo = (x > w) ? ((x - w) >> fx::kFracBits) : 0U;
  const std::uint64_t hi = (x + w + fx::kFracMask) >> fx::kFracBits;
  return CountBandU32{static_cast<std::uint32_t>(lo > UINT32_MAX ? UINT32_MAX : lo),
                      static_cast<std::uint32_t>(hi > UINT32_MAX ? UINT32_MAX : hi)};
}

/// eq 32 for a Q16 count per sample: the smallest window covering one revolution, ceil(P / x).
/// Returns UINT32_MAX for x = 0 (a stopped wheel never completes a revolution).
inline std::uint32_t samplesForFullRevolutionQ16(fx::CountQ16 x, std::uint32_t pulsesPerRev) {
  if (x.raw == 0U) {
    return UINT32_MAX;
  }
  const std::uint64_t num = std::uint64_t{pulsesPerRev} << fx::kFracBits;
  const std::uint64_t q = (num + x.raw - 1U) / x.raw;
  return q > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(q);
}

}  // namespace rwtacho::model::fixed
