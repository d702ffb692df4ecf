// Double-precision forms of the paper's equations (declared, with their numbers, in
// include/rwtacho/model/equations.hpp).
#include "rwtacho/model/equations.hpp"

#include <cmath>

namespace rwtacho::model {

Decomposition decompose(double rpm, int pulsesPerRev, double tsSec, double snapRel) {
  const double s = pulseSpacingDeg(pulsesPerRev);
  const double angle = std::fabs(degPerSample(rpm, tsSec));
  double spacings = std::floor(angle / s);
  double rem = angle - spacings * s;
  if (rem >= s * (1.0 - snapRel)) {  // e.g. 19.9999999 of a 20 deg spacing is a whole spacing
    spacings += 1.0;
    rem = 0.0;
  }
  if (rem < s * snapRel) {
    rem = 0.0;
  }
  const auto whole = static_cast<std::int64_t>(spacings);
  return Decomposition{whole / pulsesPerRev, whole % pulsesPerRev, rem};
}

std::int64_t idealCount(double rpm, int pulsesPerRev, double tsSec, std::int64_t n) {
  const Decomposition d = decompose(rpm, pulsesPerRev, tsSec);
  // eq 7, f = mod(phi_rem (n-1), 360/P) + phi_rem - 360/P, with ties decided the way decompose()
  // decides them: the paper's speeds (50 rpm, 35 rpm, 50/3 rpm, ...) put a pulse exactly on
  // phi(n) every few samples (f = 0, counted under the half-open convention), and an rpm that is
  // one ulp low (e.g. 50 rpm written as 30/(6*0.1)) would otherwise miss that pulse and shift
  // the whole 1,2,1,2 pattern of Table 2 by one sample. Same relative tolerance as decompose.
  constexpr double kTieRel = 1e-9;
  const double s = pulseSpacingDeg(pulsesPerRev);
  double m = std::fmod(d.phiRemDeg * static_cast<double>(n - 1), s);
  if (m >= s * (1.0 - kTieRel)) {  // (n-1) phi_rem is a whole number of spacings, rounded low
    m = 0.0;
  }
  const double f = m + d.phiRemDeg - s;                               // eq 7
  return d.nominalCount(pulsesPerRev) + (f >= -s * kTieRel ? 1 : 0);  // eq 6
}

CountRange idealCountRange(double rpm, int pulsesPerRev, double tsSec) {
  const std::int64_t n = decompose(rpm, pulsesPerRev, tsSec).nominalCount(pulsesPerRev);
  return CountRange{n, n + 1};
}

SpeedBounds speedBoundsIdeal(double measuredRpmValue, int pulsesPerRev, double tsSec) {
  const double w1 = oneCountRpm(pulsesPerRev, tsSec);
  return SpeedBounds{measuredRpmValue - w1, measuredRpmValue + w1};
}

int samplesToResolve(double rpm, int pulsesPerRev, double tsSec, int maxAvg, double tolRel) {
  const Decomposition d = decompose(rpm, pulsesPerRev, tsSec);
  const double frac = fractionOfNPlus1(d.phiRemDeg, pulsesPerRev);  // eq 8
  for (int navg = 1; navg <= maxAvg; ++navg) {                      // eq 15: frac = k / Navg
    const double k = frac * navg;
    if (std::fabs(k - std::round(k)) <= tolRel * navg) {
      return navg;
    }
  }
  return 0;
}

StartRegion classifyStart(double thetaSDeg, int pulsesPerRev, double thetaEDeg) {
  const double s = pulseSpacingDeg(pulsesPerRev);
  if (thetaSDeg <= thetaEDeg) {
    return StartRegion::S1;
  }
  if (thetaSDeg < s - thetaEDeg) {
    return StartRegion::S2;
  }
  return StartRegion::S3;
}

FinishRegion classifyFinish(double thetaFDeg, int pulsesPerRev, double thetaEDeg) {
  const double s = pulseSpacingDeg(pulsesPerRev);
  const bool second = thetaFDeg >= s;  // F4-F6 lie one spacing further (eq 19)
  const double t = second ? thetaFDeg - s : thetaFDeg;
  int sub = 2;
  if (t <= thetaEDeg) {
    sub = 0;
  } else if (t < s - thetaEDeg) {
    sub = 1;
  }
  return static_cast<FinishRegion>(sub + (second ? 3 : 0));
}

ChangeSet table4IdealChange(StartRegion s, FinishRegion f) {
  const int si = static_cast<int>(s);
  const int fi = static_cast<int>(f);
  // theta_f >= theta_s (eq 5): S_i reaches only F_j with (j mod 3) >= i in the first spacing,
  // and phi_rem < 360/P: S_i reaches F4..F(4+i) at most in the second.
  const bool possible = (fi < 3) ? (fi >= si) : (fi - 3 <= si);
  if (!possible) {
    return ChangeSet{0};
  }
  return ChangeSet::of(fi < 3 ? 0 : 1);
}

int table5StartChange(StartRegion s, Shift shift) {
  // S1: a pulse at the start moved forward past phi(n-1) is counted once more.
  // S3: the next pulse moved back before phi(n-1) is counted one less.
  switch (s) {
    case StartRegion::S1: return shift == Shift::Plus ? 1 : 0;
    case StartRegion::S2: return 0;
    case StartRegion::S3: return shift == Shift::Minus ? -1 : 0;
  }
  return 0;
}

int table5FinishChange(FinishRegion f, Shift shift) {
  // F1/F4: the pulse just passed moved forward beyond phi(n) is lost (-1);
  // F3/F6: the next pulse moved back before phi(n) is gained (+1); F4-F6 carry Table 4's +1.
  const int fi = static_cast<int>(f);
  const int base = fi < 3 ? 0 : 1;
  switch (fi % 3) {
    case 0: return base + (shift == Shift::Plus ? -1 : 0);
    case 2: return base + (shift == Shift::Minus ? 1 : 0);
    default: return base;
  }
}

ChangeSet table6Changes(StartRegion s, FinishRegion f) {
  if (table4IdealChange(s, f).empty()) {
    return ChangeSet{0};
  }
  ChangeSet out{0};
  constexpr Shift kShifts[] = {Shift::Minus, Shift::None, Shift::Plus};
  for (Shift a : kShifts) {
    for (Shift b : kShifts) {
      out = out | ChangeSet::of(table5StartChange(s, a) + table5FinishChange(f, b));
    }
  }
  return out;
}

PhiRemRange table8AnomalyRange(StartRegion s, FinishRegion f, int anomaly, int pulsesPerRev, double thetaEDeg) {
  if (!table6Changes(s, f).has(anomaly) || (anomaly != -1 && anomaly != 2)) {
    return PhiRemRange{false, 0.0, 0.0};
  }
  const double sp = pulseSpacingDeg(pulsesPerRev);
  const double te = thetaEDeg;
  // eq 17: the theta_s interval of each start region.
  const double sLo[] = {0.0, te, sp - te};
  const double sHi[] = {te, sp - te, sp};
  // eqs 18-19: the theta_f interval of each finish region.
  const int fi = static_cast<int>(f);
  const double off = fi < 3 ? 0.0 : sp;
  const double fLo[] = {0.0, te, sp - te};
  const double fHi[] = {te, sp - te, sp};
  const int si = static_cast<int>(s);
  // phi_rem = theta_f - theta_s (eq 5), and 0 <= phi_rem < 360/P (eq 1).
  double lo = off + fLo[fi % 3] - sHi[si];
  double hi = off + fHi[fi % 3] - sLo[si];
  lo = lo < 0.0 ? 0.0 : lo;
  hi = hi > sp ? sp : hi;
  return PhiRemRange{lo <= hi, lo, hi};
}

CountRange nonuniformCountRange(double rpm, int pulsesPerRev, double tsSec) {
  const std::int64_t n = decompose(rpm, pulsesPerRev, tsSec).nominalCount(pulsesPerRev);
  return CountRange{n - 1, n + 2};
}

SpeedBounds speedBoundsNonuniformCoarse(double measuredRpmValue, int pulsesPerRev, double tsSec) {
  const double w1 = oneCountRpm(pulsesPerRev, tsSec);
  return SpeedBounds{measuredRpmValue - 3.0 * w1, measuredRpmValue + 3.0 * w1};
}

SpeedBounds minusOneSpeedRange(std::int64_t nominal, int pulsesPerRev, double tsSec, double thetaEDeg) {
  const double w = speedOfCountRpm(nominal, pulsesPerRev, tsSec);          // w_M,PN1+N2
  return SpeedBounds{w, w + misplacementSpeedErrorRpm(thetaEDeg, tsSec)};  // eq 22
}

SpeedBounds plusTwoSpeedRange(std::int64_t nominal, int pulsesPerRev, double tsSec, double thetaEDeg) {
  const double w = speedOfCountRpm(nominal + 1, pulsesPerRev, tsSec);      // w_M,PN1+N2+1
  return SpeedBounds{w - misplacementSpeedErrorRpm(thetaEDeg, tsSec), w};  // eq 26
}

SpeedBounds minusOneErrorBand(int pulsesPerRev, double tsSec, double thetaEDeg) {
  const double w1 = oneCountRpm(pulsesPerRev, tsSec);
  return SpeedBounds{w1, w1 + misplacementSpeedErrorRpm(thetaEDeg, tsSec)};  // eq 25
}

SpeedBounds plusTwoErrorBand(int pulsesPerRev, double tsSec, double thetaEDeg) {
  const double w1 = oneCountRpm(pulsesPerRev, tsSec);
  return SpeedBounds{-w1 - misplacementSpeedErrorRpm(thetaEDeg, tsSec), -w1};  // eq 29
}

SpeedBounds speedBoundsNonuniform(double measuredRpmValue, int pulsesPerRev, double tsSec, double thetaEDeg) {
  const double w = oneCountRpm(pulsesPerRev, tsSec) + misplacementSpeedErrorRpm(thetaEDeg, tsSec);
  return SpeedBounds{measuredRpmValue - w, measuredRpmValue + w};  // eq 30
}

std::int64_t samplesForFullRevolution(double rpm, double tsSec) {
  const double perSample = std::fabs(degPerSample(rpm, tsSec));
  if (perSample <= 0.0) {
    return 0;
  }
  // ceil with a relative snap so that exactly 20 deg/sample gives 18, not 19
  const double n = kDegPerRev / perSample;
  const double r = std::round(n);
  return static_cast<std::int64_t>(std::fabs(n - r) <= 1e-9 * n ? r : std::ceil(n));
}

CountRange countBand(double mcntExactValue, double eSpacings) {
  auto lo = static_cast<std::int64_t>(std::floor(mcntExactValue - eSpacings));
  auto hi = static_cast<std::int64_t>(std::ceil(mcntExactValue + eSpacings));
  return CountRange{lo < 0 ? 0 : lo, hi < 0 ? 0 : hi};
}

}  // namespace rwtacho::model
