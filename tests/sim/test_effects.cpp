// Every effect's signature in the count log, checked against an independent expectation (the
// paper's equations, closed-form integrals of the speed, or the statistics of the random process)
// and never against numbers taken from a run of the code.
#include <cmath>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/effects/rng.hpp"
#include "sim_test_support.hpp"

namespace rwtacho {
namespace {

constexpr double kPi = 3.141592653589793;

// ------------------------------------------------------------------------------ nonuniformity

// Eq 20 and Table 8: with |d_k| <= theta_e the count is N-1 .. N+2 (N = PN1 + N2), N-1 only when
// phi_rem <= 2 theta_e and N+2 only when phi_rem >= 360/P - 2 theta_e.
TEST(SimNonuniformity, CountRangeAndTable8RegionsOverASweep) {
  const int p = 18;
  const double spacing = 20.0;
  const double thetaE = 1.0;
  effects::Rng rng(8);
  int seenMinus = 0;
  int seenPlus2 = 0;
  for (int i = 0; i < 400; ++i) {
    const double rpm = rng.uniform(34.0, 300.0);
    sim::SimRequest r = simtest::request(p, 0.1, rpm, 40, rng.uniform(0.0, 360.0), 100 + static_cast<std::uint64_t>(i));
    simtest::addEffect(r, "nonuniformity",
                       {{"theta_e", effects::formatReal(thetaE)}, {"pattern", i % 3 == 0 ? "alternating" : "random"}});
    const double perSample = rpm * 6.0 * 0.1;
    const auto n = static_cast<std::int64_t>(std::floor(perSample / spacing));
    const double phiRem = perSample - static_cast<double>(n) * spacing;
    for (auto c : simtest::run(r).counts) {
      ASSERT_GE(c, n - 1) << rpm;
      ASSERT_LE(c, n + 2) << rpm;
      if (c == n - 1) {
        ASSERT_LE(phiRem, 2.0 * thetaE + 1e-9) << "N-1 outside the Table 8 region at " << rpm << " rpm";
        ++seenMinus;
      }
      if (c == n + 2) {
        ASSERT_GE(phiRem, spacing - 2.0 * thetaE - 1e-9) << "N+2 outside the Table 8 region at " << rpm << " rpm";
        ++seenPlus2;
      }
    }
  }
  EXPECT_GT(seenMinus, 0) << "the sweep never produced N-1";
  EXPECT_GT(seenPlus2, 0) << "the sweep never produced N+2";
}

TEST(SimNonuniformity, PatternIsLockedToTheRevolution) {
  // 33.33 rpm: 18 samples per revolution, so the count pattern repeats every 18 samples
  sim::SimRequest r = simtest::request(18, 0.1, simtest::kRpm100Over3, 18 * 6, 0.3);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1.5"}});
  const auto counts = simtest::run(r).counts;
  bool varies = false;
  for (std::size_t n = 0; n + 18 < counts.size(); ++n) {
    ASSERT_EQ(counts[n], counts[n + 18]) << "n=" << n;
    varies = varies || counts[n] != 1;
  }
  EXPECT_TRUE(varies) << "an ideal tacho would count 1 every sample";
}

TEST(SimNonuniformity, PatternsPlacePulsesAsDocumented) {
  sim::SimRequest random = simtest::request(24, 0.1, 50.0, 1, 0.0, 5);
  simtest::addEffect(random, "nonuniformity", {{"theta_e", "0.7"}});
  const auto d = simtest::run(random).offsetsDeg;
  ASSERT_EQ(d.size(), 24U);
  double lo = 1e9;
  double hi = -1e9;
  for (double x : d) {
    EXPECT_LE(std::fabs(x), 0.7);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GT(hi - lo, 0.7) << "24 uniform draws in +-0.7 should spread over more than half the range";

  sim::SimRequest ecc = simtest::request(24, 0.1, 50.0, 1);
  simtest::addEffect(ecc, "nonuniformity", {{"theta_e", "0.5"}, {"pattern", "eccentric"}, {"phase", "30"}});
  const auto e = simtest::run(ecc).offsetsDeg;
  for (std::size_t k = 0; k < 24; ++k) {
    EXPECT_NEAR(e[k], 0.5 * std::sin(2.0 * kPi * static_cast<double>(k) / 24.0 + kPi / 6.0), 1e-12);
  }
}

// ------------------------------------------------------------------------------ acceleration

// The wheel angle from an independent integration of the speed (composite Simpson on a fine grid,
// split at the discontinuities), degrees.
double integrateAngleDeg(const std::function<double(double)>& rpmAt, double t1, const std::vector<double>& breaks) {
  std::vector<double> cuts{0.0};
  for (double b : breaks) {
    if (b > 0.0 && b < t1) {
      cuts.push_back(b);
    }
  }
  cuts.push_back(t1);
  double deg = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i];
    const double b = cuts[i + 1];
    const int m = 2 * std::max(1, static_cast<int>((b - a) / 1e-3));
    const double h = (b - a) / m;
    // evaluate just inside the interval so a step at its ends is on the right side
    auto f = [&](double t) { return 6.0 * rpmAt(std::clamp(t, a + 1e-12, b - 1e-12)); };
    double s = f(a) + f(b);
    for (int j = 1; j < m; ++j) {
      s += f(a + j * h) * (j % 2 == 1 ? 4.0 : 2.0);
    }
    deg += s * h / 3.0;
  }
  return deg;
}

// Cumulative count of an ideal tacho from phase 0 must be the pulses passed: within one count of
// angle / spacing at every sample (and ref_rpm the true speed).
void expectCountFollowsIntegratedSpeed(const sim::SimRequest& r, const std::function<double(double)>& rpmAt,
                                       const std::vector<double>& breaks) {
  const double spacing = 360.0 / r.setup.pulsesPerRev;
  for (bool edgePath : {false, true}) {
    const sim::SimResult res = edgePath ? simtest::runEdgePath(r) : simtest::run(r);
    ASSERT_FALSE(res.fastPath);
    std::int64_t cum = 0;
    for (std::size_t n = 0; n < res.counts.size(); ++n) {
      cum += res.counts[n];
      const double t = static_cast<double>(n + 1) * r.setup.tsSec;
      const double angle = std::fabs(integrateAngleDeg(rpmAt, t, breaks));
      ASSERT_LT(std::fabs(static_cast<double>(cum) - angle / spacing), 1.0 + 1e-6) << "sample " << n + 1;
      ASSERT_NEAR(res.refRpm[n], rpmAt(t), 1e-9 * std::max(1.0, std::fabs(rpmAt(t)))) << "sample " << n + 1;
    }
  }
}

TEST(SimAcceleration, RampCountFollowsIntegratedSpeed) {
  sim::SimRequest r = simtest::request(18, 0.1, 100.0, 60);
  simtest::addEffect(r, "acceleration", {{"rate", "150"}, {"start", "1.05"}, {"duration", "3"}});
  expectCountFollowsIntegratedSpeed(r, [](double t) { return 100.0 + 150.0 * std::clamp(t - 1.05, 0.0, 3.0); },
                                    {1.05, 4.05});
}

TEST(SimAcceleration, RampFromStandstillLikeStartCountsTheFirstPulses) {
  // regression: a steep ramp starting at t = 0 was extrapolated backwards for the edge stream's
  // warm-up and its first pulses were skipped (38 counted instead of 39 here)
  sim::SimRequest r = simtest::request(18, 0.1, 10.0, 5);
  simtest::addEffect(r, "acceleration", {{"rate", "1000"}});
  const sim::SimResult res = simtest::run(r);
  // angle(t) = 60 t + 3000 t^2 deg: 36, 132, 288, 504, 780 -> pulses passed 1, 6, 14, 25, 39
  EXPECT_EQ(res.counts, (std::vector<std::int64_t>{1, 5, 8, 11, 14}));
  expectCountFollowsIntegratedSpeed(r, [](double t) { return 10.0 + 1000.0 * t; }, {});
}

TEST(SimAcceleration, DeceleratingRampToNearStandstillAtTheEnd) {
  // 100 rpm down to 1 rpm at the last sample; the edge stream looks ahead past the end
  sim::SimRequest r = simtest::request(18, 0.1, 100.0, 99);
  simtest::addEffect(r, "acceleration", {{"rate", "-9.9"}});
  simtest::addEffect(r, "edge_jitter", {{"sigma", "0"}});
  expectCountFollowsIntegratedSpeed(r, [](double t) { return 100.0 - 9.9 * t; }, {});
}

TEST(SimAcceleration, EdgeJitterLooksAheadPastADecelerationThatWouldReverse) {
  // edge_jitter (sigma 20 ms) makes the stream look 160 ms past the last sample, into the speed
  // the wheel holds after the run (SimTrajectory.HoldsTheEndSpeedsOutsideTheRun)
  sim::SimRequest r = simtest::request(18, 0.1, 100.0, 99);
  simtest::addEffect(r, "acceleration", {{"rate", "-9.9"}});
  simtest::addEffect(r, "edge_jitter", {{"sigma", "0.02"}});
  const sim::SimResult res = simtest::run(r);
  std::int64_t cum = 0;
  for (std::size_t n = 0; n < res.counts.size(); ++n) {
    cum += res.counts[n];
    const double t = static_cast<double>(n + 1) * 0.1;
    const double pulses = 6.0 * (100.0 * t - 0.5 * 9.9 * t * t) / 20.0;
    // jitter moves an edge by at most 8 sigma = 160 ms, i.e. by less than one pulse at <= 100 rpm
    ASSERT_LT(std::fabs(static_cast<double>(cum) - pulses), 2.0) << "sample " << n + 1;
  }
}

TEST(SimAcceleration, StepCountFollowsIntegratedSpeed) {
  sim::SimRequest r = simtest::request(18, 0.1, 100.0, 50);
  simtest::addEffect(r, "acceleration", {{"step", "250"}, {"at", "2.03"}});
  expectCountFollowsIntegratedSpeed(r, [](double t) { return t >= 2.03 ? 350.0 : 100.0; }, {2.03});
}

TEST(SimAcceleration, SineCountFollowsIntegratedSpeed) {
  sim::SimRequest r = simtest::request(18, 0.1, 200.0, 80);
  simtest::addEffect(r, "acceleration", {{"sine_amp", "120"}, {"sine_period", "1.7"}, {"sine_phase", "40"}});
  expectCountFollowsIntegratedSpeed(
      r, [](double t) { return 200.0 + 120.0 * std::sin(2.0 * kPi * t / 1.7 + 40.0 * kPi / 180.0); }, {});
}

TEST(SimAcceleration, CsvProfileCountFollowsIntegratedSpeed) {
  const std::string path = ::testing::TempDir() + "/sim_profile.csv";
  std::ofstream(path) << "# a measured speed profile\nt,rpm\n0.5,50\n1.5,400\r\n3,120\n4.2,600\n";
  sim::SimRequest r = simtest::request(18, 0.1, 9999.0, 50);  // --rpm is replaced by the profile
  simtest::addEffect(r, "acceleration", {{"profile", path}});
  auto rpmAt = [](double t) {
    const double pt[][2] = {{0.5, 50}, {1.5, 400}, {3, 120}, {4.2, 600}};
    if (t <= 0.5) {
      return 50.0;
    }
    for (int i = 0; i < 3; ++i) {
      if (t <= pt[i + 1][0]) {
        return pt[i][1] + (pt[i + 1][1] - pt[i][1]) * (t - pt[i][0]) / (pt[i + 1][0] - pt[i][0]);
      }
    }
    return 600.0;
  };
  expectCountFollowsIntegratedSpeed(r, rpmAt, {0.5, 1.5, 3.0, 4.2});
}

TEST(SimAcceleration, RampPlusSineInReverse) {
  sim::SimRequest r = simtest::request(18, 0.1, -300.0, 60);
  simtest::addEffect(r, "acceleration", {{"rate", "-20"}, {"sine_amp", "50"}, {"sine_period", "0.9"}});
  expectCountFollowsIntegratedSpeed(
      r, [](double t) { return -300.0 - 20.0 * t + 50.0 * std::sin(2.0 * kPi * t / 0.9); }, {});
}

// ------------------------------------------------------------------------------ speed_ripple

// w = w_b (1 + a sin(k theta_b + psi)): the per-sample count of a fine tacho is modulated at k
// cycles per revolution with amplitude a * (mean count). Least squares on sin/cos of k theta_b
// at each sample's middle recovers it; another harmonic is absent.
struct Harmonic {
  double mean, sinAmp, cosAmp;
};

Harmonic fitHarmonic(const std::vector<std::int64_t>& counts, double degPerSample, double k, double psiRad) {
  // regress c_n = m + A sin(k th_n + psi) + B cos(k th_n + psi), th_n at the sample middle; the
  // samples cover whole revolutions, so the three regressors are orthogonal
  double sm = 0.0;
  double ss = 0.0;
  double sc = 0.0;
  for (std::size_t n = 0; n < counts.size(); ++n) {
    const double th = (static_cast<double>(n) + 0.5) * degPerSample * kPi / 180.0;
    const double c = static_cast<double>(counts[n]);
    sm += c;
    ss += c * std::sin(k * th + psiRad);
    sc += c * std::cos(k * th + psiRad);
  }
  const double n = static_cast<double>(counts.size());
  return Harmonic{sm / n, 2.0 * ss / n, 2.0 * sc / n};
}

TEST(SimSpeedRipple, ModulatesCountsAtKCyclesPerRevolution) {
  // P = 360 (1 deg spacing), 60 rpm, Ts = 10 ms: 3.6 counts per sample, 100 samples per revolution
  sim::SimRequest r = simtest::request(360, 0.01, 60.0, 1000);
  simtest::addEffect(r, "speed_ripple", {{"k", "3"}, {"fraction", "0.4"}, {"phase", "0"}});
  const auto counts = simtest::run(r).counts;
  // base angle advances 3.6 deg per sample; the speed term is a sin(3 theta_b), so the count's
  // sin coefficient is 0.4 * 3.6 (times sinc of half the 10.8 deg window, 0.9985)
  const Harmonic h3 = fitHarmonic(counts, 3.6, 3.0, 0.0);
  EXPECT_NEAR(h3.mean, 3.6, 0.01);
  EXPECT_NEAR(h3.sinAmp, 0.4 * 3.6 * 0.9985, 0.08);
  EXPECT_NEAR(h3.cosAmp, 0.0, 0.08);
  for (double other : {1.0, 2.0, 4.0}) {
    const Harmonic h = fitHarmonic(counts, 3.6, other, 0.0);
    EXPECT_LT(std::hypot(h.sinAmp, h.cosAmp), 0.08) << "harmonic " << other;
  }
}

TEST(SimSpeedRipple, CountFollowsTheRippledAngleAndRefRpmTheRippledSpeed) {
  const double rpm = 120.0;
  const double a = 0.3;
  const double k = 2.0;
  const double psi = 50.0 * kPi / 180.0;
  sim::SimRequest r = simtest::request(18, 0.1, rpm, 80, 0.0);
  simtest::addEffect(r, "speed_ripple", {{"k", "2"}, {"amplitude", "36"}, {"phase", "50"}});  // 36 rpm = 0.3 x 120
  const sim::SimResult res = simtest::run(r);
  std::int64_t cum = 0;
  for (std::size_t n = 0; n < res.counts.size(); ++n) {
    cum += res.counts[n];
    const double t = static_cast<double>(n + 1) * 0.1;
    const double thb = rpm * 6.0 * t * kPi / 180.0;  // base angle, rad
    const double theta = (thb - (a / k) * (std::cos(k * thb + psi) - std::cos(psi))) * 180.0 / kPi;
    ASSERT_LT(std::fabs(static_cast<double>(cum) - theta / 20.0), 1.0) << "sample " << n + 1;
    ASSERT_NEAR(res.refRpm[n], rpm * (1.0 + a * std::sin(k * thb + psi)), 1e-9 * rpm);
  }
}

TEST(SimSpeedRipple, AmplitudeInRpmEqualsTheSameFraction) {
  sim::SimRequest a = simtest::request(18, 0.1, 250.0, 100);
  simtest::addEffect(a, "speed_ripple", {{"k", "5"}, {"amplitude", "50"}});
  sim::SimRequest b = simtest::request(18, 0.1, 250.0, 100);
  simtest::addEffect(b, "speed_ripple", {{"k", "5"}, {"fraction", "0.2"}});
  EXPECT_EQ(simtest::run(a).counts, simtest::run(b).counts);
}

// ------------------------------------------------------------------------------ sampling clock

// 600 rpm = one revolution per 0.1 s sample: an ideal count of exactly 18 every sample. Phase
// 10 deg puts every sample boundary midway between pulses (2.78 ms from each at 3600 deg/s).
sim::SimRequest onePerRevolution(std::size_t samples, std::uint64_t seed) {
  return simtest::request(18, 0.1, 600.0, samples, 10.0, seed);
}

// A timing error at each boundary moves at most a pulse or two across it: count_n - 18 =
// e_n - e_(n-1) with small e_n, so the running sum of the deviations stays within +-2 (the +-1
// pairs), the mean stays 18 and the spread grows from 0.
void expectPairsKeepMeanWidenSpread(const std::vector<std::int64_t>& counts, const char* what) {
  std::int64_t running = 0;
  std::size_t deviating = 0;
  for (auto c : counts) {
    running += c - 18;
    ASSERT_LE(std::abs(running), 2) << what << ": deviations do not come in compensating pairs";
    deviating += c != 18 ? 1 : 0;
  }
  EXPECT_NEAR(simtest::mean(counts), 18.0, 2.0 / static_cast<double>(counts.size())) << what;
  EXPECT_GT(simtest::variance(counts), 0.02) << what;
  EXPECT_GT(deviating, counts.size() / 50) << what;
}

TEST(SimSamplingJitter, KeepsTheMeanWidensTheSpreadInPlusMinusOnePairs) {
  const sim::SimResult clean = simtest::run(onePerRevolution(2000, 1));
  EXPECT_DOUBLE_EQ(simtest::variance(clean.counts), 0.0);
  sim::SimRequest r = onePerRevolution(2000, 1);
  simtest::addEffect(r, "sampling_jitter", {{"sigma", "1.5e-3"}});
  const sim::SimResult res = simtest::run(r);
  EXPECT_TRUE(res.fastPath);
  expectPairsKeepMeanWidenSpread(res.counts, "sampling_jitter");
}

TEST(SimSamplingJitter, SigmaAboveQuarterPeriodIsRejected) {
  sim::SimRequest r = onePerRevolution(10, 1);
  simtest::addEffect(r, "sampling_jitter", {{"sigma", "0.03"}});
  EXPECT_NE(simtest::planError(r).find("sigma must be at most Ts/4"), std::string::npos);
}

// clock_drift: the true period is Ts (1 + ppm 1e-6); the log keeps the nominal times. Over N
// samples the wheel turns w N Ts (1 + ppm 1e-6), so the total count is that / spacing to within
// one count: the mean is biased by exactly the ppm.
TEST(SimClockDrift, BiasesTheMeanCountByThePpm) {
  for (double ppm : {2000.0, -750.0, 25.0}) {
    sim::SimRequest r = simtest::request(18, 0.1, 6000.0, 1000, 0.5);
    simtest::addEffect(r, "clock_drift", {{"ppm", effects::formatReal(ppm)}});
    const sim::SimResult res = simtest::run(r);
    const double expectedTotal = 180.0 * 1000.0 * (1.0 + ppm * 1e-6);
    EXPECT_LE(std::fabs(static_cast<double>(simtest::sum(res.counts)) - expectedTotal), 1.0) << ppm;
    EXPECT_DOUBLE_EQ(res.tNominal.back(), 1000 * 0.1) << "nominal times are logged";
    EXPECT_DOUBLE_EQ(res.refRpm.back(), 6000.0);
  }
}

// ------------------------------------------------------------------------------ edge effects

sim::SimRequest fastWheel(std::size_t samples, std::uint64_t seed) {
  return simtest::request(18, 0.1, 6000.0, samples, 3.3, seed);  // 180 pulses per sample
}

TEST(SimMissedPulses, LowersTheMeanByTheFractionP) {
  const sim::SimResult clean = simtest::run(fastWheel(2000, 4));
  for (double p : {0.1, 0.02}) {
    sim::SimRequest r = fastWheel(2000, 4);
    simtest::addEffect(r, "missed_pulses", {{"p", effects::formatReal(p)}});
    const sim::SimResult res = simtest::run(r);
    const double total = static_cast<double>(simtest::sum(clean.counts));
    // binomial: sd of the missed fraction sqrt(p(1-p)/n); allow 5 sd
    const double tol = 5.0 * std::sqrt(p * (1.0 - p) / total);
    EXPECT_NEAR(static_cast<double>(simtest::sum(res.counts)) / total, 1.0 - p, tol) << p;
    for (std::size_t n = 0; n < res.counts.size(); ++n) {
      ASSERT_LE(res.counts[n], clean.counts[n]) << "a missed pulse can only lower a count";
    }
  }
}

TEST(SimMissedPulses, ZeroAndOneAreNothingAndEverything) {
  const sim::SimResult clean = simtest::run(fastWheel(100, 4));
  sim::SimRequest none = fastWheel(100, 4);
  simtest::addEffect(none, "missed_pulses", {{"p", "0"}});
  EXPECT_EQ(simtest::run(none).counts, clean.counts);
  sim::SimRequest all = fastWheel(100, 4);
  simtest::addEffect(all, "missed_pulses", {{"p", "1"}});
  EXPECT_EQ(simtest::sum(simtest::run(all).counts), 0);
}

TEST(SimSpuriousPulses, RaisesTheMeanByRateTimesTsWhateverTheSpeed) {
  for (double rpm : {60.0, 3000.0}) {
    const sim::SimResult clean = simtest::run(simtest::request(18, 0.1, rpm, 5000, 3.3, 9));
    sim::SimRequest r = simtest::request(18, 0.1, rpm, 5000, 3.3, 9);
    simtest::addEffect(r, "spurious_pulses", {{"rate", "4"}});
    const sim::SimResult res = simtest::run(r);
    const double extra = static_cast<double>(simtest::sum(res.counts) - simtest::sum(clean.counts));
    // Poisson with mean rate * duration = 2000: allow 5 sd
    EXPECT_NEAR(extra, 4.0 * 500.0, 5.0 * std::sqrt(2000.0)) << rpm;
    for (std::size_t n = 0; n < res.counts.size(); ++n) {
      ASSERT_GE(res.counts[n], clean.counts[n]) << "a spurious pulse can only raise a count";
    }
  }
}

TEST(SimEdgeJitter, KeepsTheMeanWidensTheSpreadInPlusMinusOnePairs) {
  sim::SimRequest r = onePerRevolution(2000, 2);
  simtest::addEffect(r, "edge_jitter", {{"sigma", "1.5e-3"}});
  const sim::SimResult res = simtest::run(r);
  EXPECT_FALSE(res.fastPath);
  expectPairsKeepMeanWidenSpread(res.counts, "edge_jitter");
  sim::SimRequest zero = onePerRevolution(200, 2);
  simtest::addEffect(zero, "edge_jitter", {{"sigma", "0"}});
  for (auto c : simtest::run(zero).counts) {
    ASSERT_EQ(c, 18);
  }
}

// debounce: an edge within min_spacing of the last accepted one is dropped. When pulses come
// every dt < min_spacing, accepted edges are ceil(min_spacing/dt) dt apart, so the count
// saturates between Ts/(min_spacing + dt) and Ts/min_spacing (+1 for where the window starts).
TEST(SimDebounce, SaturatesNearTsOverMinSpacingAtHighSpeed) {
  const double tau = 7e-4;  // Ts / tau = 142.9
  for (double rpm : {40000.0, 60000.0, 123456.0}) {
    sim::SimRequest r = simtest::request(18, 0.1, rpm, 200, 1.0);
    simtest::addEffect(r, "debounce", {{"min_spacing", effects::formatReal(tau)}});
    const sim::SimResult res = simtest::run(r);
    const double dt = 60.0 / (rpm * 18.0);
    const double lo = 0.1 / (tau + dt);
    const double hi = 0.1 / tau;
    for (auto c : res.counts) {
      ASSERT_GE(static_cast<double>(c), std::floor(lo)) << rpm;
      ASSERT_LE(static_cast<double>(c), std::floor(hi) + 1.0) << rpm;
    }
    EXPECT_NEAR(simtest::mean(res.counts), 0.1 / (std::ceil(tau / dt) * dt), 0.05) << rpm;
  }
}

TEST(SimDebounce, NoEffectWhilePulsesAreFartherApartThanMinSpacing) {
  const sim::SimResult clean = simtest::run(simtest::request(18, 0.1, 3000.0, 100, 1.0));  // dt = 1.1 ms
  sim::SimRequest r = simtest::request(18, 0.1, 3000.0, 100, 1.0);
  simtest::addEffect(r, "debounce", {{"min_spacing", "1e-3"}});
  EXPECT_EQ(simtest::run(r).counts, clean.counts);
}

TEST(SimDebounce, LosesTheClosestMisplacedPairFirst) {
  // pulse 1 moved from 20 to 0.2 deg: 0.2 deg after pulse 0, 55.6 us at 600 rpm; every other gap
  // is at least 19.8 deg (5.5 ms). A 100 us debounce drops pulse 1 once per revolution.
  std::vector<double> offsets(18, 0.0);
  offsets[1] = -19.8;
  sim::SimRequest r = simtest::request(18, 0.1, 600.0, 50, 10.0);
  simtest::addEffect(r, "nonuniformity", {{"offsets", simtest::joinList(offsets)}});
  simtest::addEffect(r, "debounce", {{"min_spacing", "1e-4"}});
  for (auto c : simtest::run(r).counts) {
    ASSERT_EQ(c, 17);
  }
}

// ------------------------------------------------------------------------------ counter_width

TEST(SimCounterWidth, WrapsCountsModuloTwoToTheBits) {
  sim::SimRequest clean = simtest::request(18, 0.1, 6000.0, 200, 0.0, 3);  // 180 per sample
  simtest::addEffect(clean, "nonuniformity", {{"theta_e", "1"}});
  const sim::SimResult base = simtest::run(clean);
  for (int bits : {4, 6, 7, 8, 32}) {
    sim::SimRequest r = clean;
    simtest::addEffect(r, "counter_width", {{"bits", std::to_string(bits)}});
    const sim::SimResult res = simtest::run(r);
    const std::int64_t mod = bits >= 32 ? (std::int64_t{1} << 32) : (std::int64_t{1} << bits);
    for (std::size_t n = 0; n < res.counts.size(); ++n) {
      ASSERT_EQ(res.counts[n], base.counts[n] % mod) << bits << " bits";
      ASSERT_LT(res.counts[n], mod);
    }
  }
  sim::SimRequest six = simtest::request(18, 0.1, 6000.0, 5, 3.0);
  simtest::addEffect(six, "counter_width", {{"bits", "6"}});
  for (auto c : simtest::run(six).counts) {
    EXPECT_EQ(c, 180 % 64);  // 52
  }
}

// ------------------------------------------------------------------------------ freezing_latch

// A frozen latch reads the counter it read before: the sample logs 0 and the next one both
// samples' pulses, so the cumulative count rejoins the wheel after every freeze; freezes come at
// the rate p among the samples that can freeze (not the catch-ups).
TEST(SimFreezingLatch, ZeroThenBothSamplesPulsesAtRateP) {
  const sim::SimRequest clean = simtest::request(18, 0.1, 437.0, 4000, 7.0, 11);  // 13.1 per sample
  const sim::SimResult base = simtest::run(clean);
  sim::SimRequest r = clean;
  simtest::addEffect(r, "freezing_latch", {{"p", "0.02"}});
  const sim::SimResult res = simtest::run(r);
  ASSERT_EQ(res.counts.size(), base.counts.size());
  std::int64_t freezes = 0;
  std::int64_t cum = 0;
  std::int64_t cumBase = 0;
  for (std::size_t n = 0; n < res.counts.size(); ++n) {
    cum += res.counts[n];
    cumBase += base.counts[n];
    if (res.counts[n] == 0) {
      ++freezes;
      ASSERT_LT(n + 1, res.counts.size());
      EXPECT_EQ(res.counts[n + 1], base.counts[n] + base.counts[n + 1]) << n;
      EXPECT_EQ(cum, cumBase - base.counts[n]);  // paused for one sample
    } else {
      EXPECT_EQ(cum, cumBase) << n;  // and rejoined
    }
  }
  // Bernoulli(0.02) over the about 4000 / 1.02 samples that may freeze: 78 +- 8.8
  const double expected = 0.02 * 4000.0 / 1.02;
  EXPECT_NEAR(static_cast<double>(freezes), expected, 4.0 * std::sqrt(expected));
}

// ------------------------------------------------------------------------------ combinations

TEST(SimCombinedEffects, CounterWidthWrapsWhateverCameBefore) {
  sim::SimRequest r = simtest::request(18, 0.1, 4000.0, 300, 2.0, 21);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});
  simtest::addEffect(r, "acceleration", {{"rate", "30"}});
  simtest::addEffect(r, "missed_pulses", {{"p", "0.05"}});
  simtest::addEffect(r, "spurious_pulses", {{"rate", "2"}});
  simtest::addEffect(r, "edge_jitter", {{"sigma", "2e-6"}});
  const sim::SimResult unwrapped = simtest::run(r);
  simtest::addEffect(r, "counter_width", {{"bits", "7"}});
  const sim::SimResult wrapped = simtest::run(r);
  for (std::size_t n = 0; n < wrapped.counts.size(); ++n) {
    ASSERT_EQ(wrapped.counts[n], unwrapped.counts[n] % 128);
  }
  // and the unwrapped total is the angle turned, less the missed fraction, plus the spurious
  const double pulses = (4000.0 * 30.0 + 0.5 * 30.0 * 30.0 * 30.0) * 6.0 / 20.0;  // 30 s ramp
  const double expected = (pulses + 2.0 * 30.0) * 0.95;  // spurious pulses reach the receiver too
  EXPECT_NEAR(static_cast<double>(simtest::sum(unwrapped.counts)), expected,
              5.0 * std::sqrt(pulses * 0.05 * 0.95 + 60.0) + 2.0);
}

TEST(SimCombinedEffects, SpuriousPulsesPassTheReceiverAndCanBeMissed) {
  // physical order on the line: jitter -> spurious -> missed -> debounce
  sim::SimRequest r = simtest::request(18, 0.1, 1000.0, 100, 1.0);
  simtest::addEffect(r, "spurious_pulses", {{"rate", "50"}});
  simtest::addEffect(r, "missed_pulses", {{"p", "1"}});
  EXPECT_EQ(simtest::sum(simtest::run(r).counts), 0);
}

TEST(SimCombinedEffects, DebounceIsLastAndBoundsEverything) {
  sim::SimRequest r = simtest::request(18, 0.1, 20000.0, 100, 1.0);
  simtest::addEffect(r, "spurious_pulses", {{"rate", "1000"}});
  simtest::addEffect(r, "edge_jitter", {{"sigma", "1e-5"}});
  simtest::addEffect(r, "debounce", {{"min_spacing", "0.03"}});  // at most 4 per 0.1 s
  for (auto c : simtest::run(r).counts) {
    ASSERT_LE(c, 4);
    ASSERT_GE(c, 2);
  }
}

TEST(SimCombinedEffects, NonuniformityWithRippleAndSamplingClock) {
  // clock and geometry effects with a rippled trajectory: the edge path must still count every
  // pulse once: the total is the pulses in the angle turned between the first and last instants
  sim::SimRequest r = simtest::request(18, 0.1, 800.0, 500, 0.25, 5);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});
  simtest::addEffect(r, "speed_ripple", {{"k", "2"}, {"fraction", "0.05"}});
  simtest::addEffect(r, "clock_drift", {{"ppm", "300"}});
  const sim::SimResult res = simtest::run(r);
  const double turned = 800.0 * 6.0 * 50.0 * (1.0 + 300e-6);
  // pulses in an interval: within 1 of length/spacing, plus 2 theta_e / spacing for the
  // misplacement, plus the ripple's angle offset (at most 2a/k rad) at the end, / spacing
  const double tol = 1.0 + 2.0 * 1.0 / 20.0 + (2.0 * 0.05 / 2.0) * 180.0 / kPi / 20.0;
  EXPECT_NEAR(static_cast<double>(simtest::sum(res.counts)), turned / 20.0, tol);
}

}  // namespace
}  // namespace rwtacho
