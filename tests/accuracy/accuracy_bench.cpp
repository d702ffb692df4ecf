// Accuracy benchmark of the speed estimators against the bounds they claim (docs/accuracy.md).
//
//   accuracy_bench [--smoke] [--out DIR] [--doc FILE]
//
// Sweep: speed (1 to 6000 rpm, slow speeds, speeds whose mcnt_exact is within 0.003 of an
// integer), P in {18, 24, 30}, Ts in {0.1, 0.125} s, theta_e in {0, 0.5, 1} deg, random
// misplacement patterns from seeds, speed steps and ramps. Streams are exact (the capture-wheel
// generator of the core tests: integer angles, edge times floored to a 1 MHz capture timer).
// Every flight estimator runs as the flight core runs it: a SpeedTask configured with it
// (TachoConfig::estimator; the capture kinds with a CapturePath fed through an EdgeRing, as the
// edge ISR does), its output read from the telemetry (estCountQ16 / estUncertaintyQ16).
// Estimators: raw M-method, M with a fixed 4-sample moving average, M with the eq-32 window,
// M with the true pattern applied to the two window ends (the best a counts-only calibration can
// do), the calibrated estimator (W 4), the T-method over one revolution and the M/T method (W 4).
// Metrics after settling: worst and RMS speed error, the fraction of samples outside each
// estimator's own claim (must be zero), step-response delay; the goals as pass/fail.
// Writes DIR/*.dat for gnuplot and the markdown results to --doc. Exit status 1 if a goal or the
// zero-outside-claim rule fails. --smoke runs a small subset (CI).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "capture_task.hpp"
#include "capture_wheel.hpp"
#include "rwtacho/model/equations.hpp"
#include "test_support.hpp"

namespace {

using rwtacho::core::CaptureTimer;
using rwtacho::core::EstimatorKind;
using rwtacho::core::SpeedEstimate;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoTelemetry;
namespace status = rwtacho::core::status;
using rwtacho::testing::CaptureWheel;
using rwtacho::testing::EdgeSample;

constexpr std::int64_t kRev = CaptureWheel::kRev;
constexpr std::uint32_t kHz = 1'000'000U;
constexpr std::uint16_t kW = 4U;
constexpr std::uint32_t kMaxAccelRpmPerSec = 200U;

enum Est { RawM, Ma4, MaEq32, OracleCounts, Calibrated, TRev, Mt4, kEstimators };
const char* kName[kEstimators] = {
    "M (raw, eq 30)",   "M + moving average W=4", "M + eq-32 window", "M + true pattern, counts only (W=4)",
    "calibrated (W=4)", "T (one revolution)",     "M/T (W=4)"};
const char* kKey[kEstimators] = {"raw", "ma4", "eq32", "oracle", "cal", "t", "mt"};

struct Stat {
  double worstRpm = 0.0;  // max |error|
  double sumSq = 0.0;
  double worstRatio = 0.0;  // max |error| / (w_1CNT / W) (W of the estimator; 1 for T and raw)
  std::uint64_t n = 0;
  std::uint64_t outside = 0;  // samples outside the estimator's own claim
  double claimRpm = 0.0;      // largest claim
  void add(double errRpm, double ratio, bool out, double claim) {
    worstRpm = std::max(worstRpm, std::fabs(errRpm));
    worstRatio = std::max(worstRatio, ratio);
    sumSq += errRpm * errRpm;
    ++n;
    outside += out ? 1U : 0U;
    claimRpm = std::max(claimRpm, claim);
  }
  void merge(const Stat& o) {
    worstRpm = std::max(worstRpm, o.worstRpm);
    worstRatio = std::max(worstRatio, o.worstRatio);
    sumSq += o.sumSq;
    n += o.n;
    outside += o.outside;
    claimRpm = std::max(claimRpm, o.claimRpm);
  }
  double rms() const { return n ? std::sqrt(sumSq / static_cast<double>(n)) : 0.0; }
};

struct Case {
  std::uint32_t pulses;
  std::uint32_t tsUs;
  std::uint32_t thetaMdeg;
  double rpm;
  std::uint64_t seed;
};

std::uint64_t eQ16Of(const Case& c) { return rwtacho::model::fixed::misplacementQ16(c.thetaMdeg, c.pulses); }

/// One estimator as the flight core runs it: a SpeedTask with that estimator configured, a
/// CapturePath on a 1 MHz 32-bit timer and its edge ring (filled as the edge ISR would:
/// capture_task.hpp).
class TaskRun {
 public:
  TaskRun(const Case& c, EstimatorKind kind, std::uint16_t w, const CaptureWheel& wheel,
          std::uint32_t maxAccelRpmPerSec = kMaxAccelRpmPerSec)
      : run_(CaptureTimer{kHz, 32U}) {
    TachoConfig cfg = rwtacho::core::defaultConfig();
    cfg.pulsesPerRev = c.pulses;
    cfg.samplePeriodUs = c.tsUs;
    cfg.windowSamples = w;
    cfg.thetaEMilliDeg = c.thetaMdeg;
    cfg.maxRpm = 6'500U;
    cfg.maxAccelRpmPerSec = maxAccelRpmPerSec;
    cfg.estimator = kind;
    const rwtacho::core::ConfigError e = run_.start(cfg, wheel.edgeTotal(), wheel.tickRaw());
    if (e != rwtacho::core::ConfigError::Ok) {
      std::fprintf(stderr, "accuracy_bench: the flight core rejects P %u Ts %u W %u: %s\n", c.pulses, c.tsUs, w,
                   rwtacho::core::configErrorName(e));
      std::exit(2);
    }
  }
  const TachoTelemetry& step(const EdgeSample& s, std::uint32_t edgeTotal) {
    run_.push(s);
    const TachoTelemetry& t = run_.sample(edgeTotal, s.tickRaw);
    flagged_ += (t.status & (status::kBandLow | status::kBandHigh)) != 0U ? 1U : 0U;
    return t;
  }
  /// The configured estimator's output with its claim (telemetry est* fields): a capture
  /// estimate, or the moving average of a full window.
  SpeedEstimate estimate() const {
    const TachoTelemetry& t = run_.task.telemetry();
    const bool capture = run_.task.config().estimator != EstimatorKind::MovingAverage;
    const bool valid = capture ? (t.status & status::kCaptureEstimate) != 0U : (t.status & status::kWindowFull) != 0U;
    return SpeedEstimate{valid, t.estCountQ16, t.estUncertaintyQ16, 0U, 0U, t.remainingMisplacementQ16};
  }
  const TachoTelemetry& telemetry() const { return run_.task.telemetry(); }
  bool learned() const { return run_.path.patternLearned(); }
  const rwtacho::core::PulseHealthStatus& health() const { return run_.path.health(); }
  /// Counts the flight monitor flagged on this healthy wheel (must stay 0).
  std::uint32_t flagged() const { return flagged_; }

 private:
  rwtacho::testing::CaptureTask run_;
  std::uint32_t flagged_ = 0U;
};

struct Offsets {
  std::int64_t d[256];
};
Offsets makeOffsets(const Case& c) {
  Offsets o{};
  rwtacho::testing::Rng rng(c.seed * 7919U + c.pulses);
  const std::int64_t maxOff = static_cast<std::int64_t>(c.thetaMdeg) * 1'000'000 - 1;
  for (std::uint32_t k = 0U; k < c.pulses; ++k) {
    o.d[k] = maxOff <= 0 ? 0 : rng.uniformSigned(-maxOff, maxOff);  // uniform within +-theta_e
  }
  return o;
}

/// Gap index (unwrapped pulse number of the last pulse at or below phi), for the oracle.
std::int64_t gapOf(std::int64_t phi, const Offsets& o, std::uint32_t p) {
  const std::int64_t s = kRev / p;
  std::int64_t j = CaptureWheel::floorDiv(phi, s) + 2;
  for (int i = 0; i < 6; ++i) {
    const std::int64_t rev = CaptureWheel::floorDiv(j, p);
    const std::int64_t k = j - rev * p;
    const std::int64_t pos = rev * kRev + k * kRev / p + o.d[k];
    if (pos <= phi) {
      return j;
    }
    --j;
  }
  return j;
}

/// One run: settle, then measure at constant speed. Adds to `st` per estimator.
struct Run {
  Case c;
  double w1;  // w_M,1CNT rpm
  std::uint32_t eq32;
  Stat st[kEstimators];
  bool calConverged = false;
  std::uint32_t falseAlarms = 0U;  // counts the flight monitor flagged (healthy wheel: must be 0)
};

std::uint32_t eq32Window(double rpm, std::uint32_t tsUs) {
  const double w = std::ceil(60.0 / (rpm * tsUs * 1e-6) - 1e-9);
  return static_cast<std::uint32_t>(std::clamp(w, 1.0, 128.0));
}

double rpmOf(std::uint64_t xQ16, const Case& c) {
  return static_cast<double>(xQ16) / 65536.0 * 60.0 / (c.pulses * c.tsUs * 1e-6);
}

Run runCase(const Case& c, bool smoke) {
  Run r{c, 60.0 / (c.pulses * c.tsUs * 1e-6), eq32Window(c.rpm, c.tsUs), {}, false, 0U};
  const Offsets off = makeOffsets(c);
  const auto periodTicks = static_cast<std::int64_t>(std::uint64_t{c.tsUs} * kHz / 1'000'000U);
  rwtacho::testing::Rng rng(c.seed * 31U + 7U);
  const std::int64_t start = rng.uniformSigned(0, kRev - 1);
  auto wheel = std::make_unique<CaptureWheel>(c.pulses, off.d, periodTicks, 32U, start);
  const auto rate = static_cast<std::int64_t>(std::llround(c.rpm * 6.0 * c.tsUs * 1e3));  // ndeg per period
  wheel->setRate(rate);
  const double xTrue = static_cast<double>(rate) * c.pulses / static_cast<double>(kRev);  // counts per period
  // the flight estimators, each in its own SpeedTask
  auto cal = std::make_unique<TaskRun>(c, EstimatorKind::Calibrated, kW, *wheel);
  auto mt = std::make_unique<TaskRun>(c, EstimatorKind::MtMethod, kW, *wheel);
  auto tm = std::make_unique<TaskRun>(c, EstimatorKind::TMethod, kW, *wheel);
  auto raw = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, 1U, *wheel);
  auto ma4 = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, kW, *wheel);
  auto ma32 = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, static_cast<std::uint16_t>(r.eq32), *wheel);
  TaskRun* const runs[] = {cal.get(), mt.get(), tm.get(), raw.get(), ma4.get(), ma32.get()};
  const std::uint64_t e = eQ16Of(c);
  const double eSp = static_cast<double>(e) / 65536.0;
  const double samplesPerRev = kRev / static_cast<double>(rate);
  const auto settle = static_cast<std::uint32_t>(std::max({30.0, 9.0 * samplesPerRev + 10.0, r.eq32 + 2.0}));
  const auto measure =
      static_cast<std::uint32_t>(std::min(smoke ? 300.0 : 2000.0, std::max(100.0, 2.0 * samplesPerRev)));
  std::vector<std::uint32_t> counts;
  std::vector<std::int64_t> gaps;
  counts.reserve(settle + measure);
  gaps.push_back(gapOf(wheel->phi(), off, c.pulses));
  auto s = std::make_unique<EdgeSample>();
  for (std::uint32_t n = 1U; n <= settle + measure; ++n) {
    wheel->turn(*s);
    for (TaskRun* t : runs) {
      t->step(*s, wheel->edgeTotal());
    }
    counts.push_back(s->count);
    gaps.push_back(gapOf(wheel->phi(), off, c.pulses));
    if (n <= settle) {
      continue;
    }
    r.calConverged = cal->learned();
    {  // the true pattern on the window ends, counts only: S + m_b - m_a, m_k the gap centre
      const std::int64_t b = gaps[gaps.size() - 1U];
      const std::int64_t a = gaps[gaps.size() - 1U - kW];
      auto mid = [&](std::int64_t j) {
        const std::int64_t k = ((j % c.pulses) + c.pulses) % c.pulses;
        const std::int64_t k1 = (k + 1) % c.pulses;
        return (static_cast<double>(off.d[k]) + static_cast<double>(off.d[k1])) / 2.0 / (kRev / c.pulses);
      };
      const double x = (static_cast<double>(b - a) + mid(b) - mid(a)) / kW;
      const double err = (x - xTrue) * r.w1;
      const double claim = (1.0 + eSp) / kW * r.w1;
      r.st[OracleCounts].add(err, std::fabs(err) / (r.w1 / kW), std::fabs(err) >= claim, claim);
    }
    auto addEst = [&](Est which, const SpeedEstimate& est, double w) {
      if (!est.valid) {
        return;
      }
      const double err = (rpmOf(est.xQ16, c) - c.rpm);
      const double claim = rpmOf(est.uQ16 + 1U, c);  // +1 LSB: the truth here is exact
      r.st[which].add(err, std::fabs(err) / (r.w1 / w), std::fabs(err) >= claim, claim);
    };
    addEst(RawM, raw->estimate(), 1.0);
    addEst(Ma4, ma4->estimate(), kW);
    addEst(MaEq32, ma32->estimate(), r.eq32);
    addEst(Calibrated, cal->estimate(), kW);
    addEst(Mt4, mt->estimate(), kW);
    addEst(TRev, tm->estimate(), 1.0);
  }
  for (const TaskRun* t : runs) {
    r.falseAlarms += t->flagged();
  }
  return r;
}

/// Step response at constant P, Ts, theta_e: hold `from` rpm (learned), ramp at the maximum
/// acceleration to `to`, hold. Delay: samples from the start of the ramp until the estimate
/// stays within `tolRpm` of the new speed.
struct StepResult {
  std::uint32_t delay[kEstimators + 3];  // + calibrated W 1, 2, 3
  std::uint32_t falseAlarms;             // counts the flight monitor flagged during the step (must be 0)
  std::vector<double> trace[kEstimators + 3];
};
StepResult stepResponse(const Case& c, double to, double tolRpm, std::FILE* traceOut) {
  StepResult res{};
  const Offsets off = makeOffsets(c);
  const auto periodTicks = static_cast<std::int64_t>(std::uint64_t{c.tsUs} * kHz / 1'000'000U);
  auto wheel = std::make_unique<CaptureWheel>(c.pulses, off.d, periodTicks, 32U, 12'345'678'901LL);
  auto rateOf = [&](double rpm) { return static_cast<std::int64_t>(std::llround(rpm * 6.0 * c.tsUs * 1e3)); };
  wheel->setRate(rateOf(c.rpm));
  const std::uint32_t eq32 = eq32Window(std::min(c.rpm, to), c.tsUs);
  std::unique_ptr<TaskRun> cal[4];
  for (std::uint16_t w = 1U; w <= 4U; ++w) {
    cal[w - 1U] = std::make_unique<TaskRun>(c, EstimatorKind::Calibrated, w, *wheel);
  }
  auto tm = std::make_unique<TaskRun>(c, EstimatorKind::TMethod, kW, *wheel);
  auto mt = std::make_unique<TaskRun>(c, EstimatorKind::MtMethod, kW, *wheel);
  auto raw = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, 1U, *wheel);
  auto ma4 = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, kW, *wheel);
  auto ma32 = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, static_cast<std::uint16_t>(eq32), *wheel);
  TaskRun* const runs[] = {cal[0].get(), cal[1].get(), cal[2].get(), cal[3].get(), tm.get(),
                           mt.get(),     raw.get(),    ma4.get(),    ma32.get()};
  const double samplesPerRev = kRev / static_cast<double>(rateOf(c.rpm));
  const auto settle = static_cast<std::uint32_t>(9.0 * samplesPerRev + 10.0);
  const std::uint32_t after = 60U;
  // ramp: accel (ndeg per period^2) at the maximum rate, rounded to even
  const double accelNdeg = kMaxAccelRpmPerSec * 6.0 * (c.tsUs * 1e-6) * (c.tsUs * 1e-6) * 1e9;
  const std::int64_t target = rateOf(to);
  auto s = std::make_unique<EdgeSample>();
  std::uint32_t lastBad[kEstimators + 3] = {};
  for (std::uint32_t n = 1U; n <= settle + after; ++n) {
    if (n > settle) {  // ramp towards the target, at most the maximum acceleration per period
      const std::int64_t rate = wheel->rate();
      const auto step = static_cast<std::int64_t>(accelNdeg) & ~std::int64_t{1};
      const std::int64_t diff = target - rate;
      const std::int64_t a = diff > step ? step : (diff < -step ? -step : (diff & ~std::int64_t{1}));
      wheel->setAccel(a);
    }
    wheel->turn(*s);
    if (wheel->rate() == target) {
      wheel->setAccel(0);
    }
    for (TaskRun* t : runs) {
      t->step(*s, wheel->edgeTotal());
    }
    if (n <= settle) {
      continue;
    }
    const std::uint32_t k = n - settle;
    double x[kEstimators + 3];
    x[RawM] = rpmOf(raw->estimate().xQ16, c);
    x[Ma4] = rpmOf(ma4->estimate().xQ16, c);
    x[MaEq32] = rpmOf(ma32->estimate().xQ16, c);
    x[OracleCounts] = x[Ma4];
    x[Calibrated] = rpmOf(cal[3]->estimate().xQ16, c);
    x[TRev] = rpmOf(tm->estimate().xQ16, c);
    x[Mt4] = rpmOf(mt->estimate().xQ16, c);
    for (std::uint32_t w = 1U; w <= 3U; ++w) {
      x[kEstimators + w - 1U] = rpmOf(cal[w - 1U]->estimate().xQ16, c);
    }
    for (std::uint32_t i = 0U; i < kEstimators + 3U; ++i) {
      // strictly within (an ideal tacho's error is below one count over the window), and not by
      // the flight estimates' Q16 rounding alone: 1e-3 rpm is two LSB at these P and Ts
      if (std::fabs(x[i] - to) > tolRpm - 1e-3) {
        lastBad[i] = k;
      }
      res.trace[i].push_back(x[i]);
    }
    if (traceOut != nullptr) {
      std::fprintf(traceOut, "%u %.6f", k, wheel->rate() / (6.0 * c.tsUs * 1e3));
      for (double v : x) {
        std::fprintf(traceOut, " %.6f", v);
      }
      std::fprintf(traceOut, "\n");
    }
  }
  for (const TaskRun* t : runs) {
    res.falseAlarms += t->flagged();
  }
  for (std::uint32_t i = 0U; i < kEstimators + 3U; ++i) {
    res.delay[i] = lastBad[i];  // the estimate is within tol from sample lastBad + 1 on
  }
  return res;
}

/// Pulse health: a dead or doubled pulse appears on a learned wheel; revolutions until flagged
/// and whether the index is right; and whether the count-only path (the moving average and the
/// flight monitor on the same counts) raised anything within the same samples.
struct HealthResult {
  double revsToFlag;  // < 0: never flagged
  bool indexRight;
  bool countsFlagged;
};
HealthResult healthCase(const Case& c, bool doubled, std::uint32_t maxAccelRpmPerSec) {
  const Offsets off = makeOffsets(c);
  const auto periodTicks = static_cast<std::int64_t>(std::uint64_t{c.tsUs} * kHz / 1'000'000U);
  const std::int64_t start = 1'000'000'000LL * 360 / c.pulses / 2;  // half a spacing: first edge is pulse 1
  auto wheel = std::make_unique<CaptureWheel>(c.pulses, off.d, periodTicks, 32U, start);
  const auto rate = static_cast<std::int64_t>(std::llround(c.rpm * 6.0 * c.tsUs * 1e3));
  wheel->setRate(rate);
  auto cal = std::make_unique<TaskRun>(c, EstimatorKind::Calibrated, kW, *wheel, maxAccelRpmPerSec);
  auto counts = std::make_unique<TaskRun>(c, EstimatorKind::MovingAverage, kW, *wheel, maxAccelRpmPerSec);
  auto s = std::make_unique<EdgeSample>();
  const double samplesPerRev = kRev / static_cast<double>(rate);
  const auto settle = static_cast<std::uint32_t>(9.0 * samplesPerRev + 10.0);
  auto step = [&] {
    wheel->turn(*s);
    cal->step(*s, wheel->edgeTotal());
    counts->step(*s, wheel->edgeTotal());
  };
  for (std::uint32_t n = 0U; n < settle; ++n) {
    step();
  }
  const std::uint32_t bad = c.pulses / 3U;
  const std::uint32_t seqAtFault = wheel->edgeTotal();
  const std::uint64_t countsFlaggedBefore = counts->flagged();
  if (doubled) {
    wheel->setDoubledPulse(static_cast<std::int32_t>(bad), 25);
  } else {
    wheel->setDeadPulse(static_cast<std::int32_t>(bad));
  }
  // the count-only path is watched over two revolutions whatever the capture path does
  const auto limit = static_cast<std::uint32_t>(3.0 * samplesPerRev + 2.0);
  const auto countsLimit = static_cast<std::uint32_t>(2.0 * samplesPerRev + 1.0);
  HealthResult r{-1.0, false, false};
  for (std::uint32_t n = 1U; n <= limit && (r.revsToFlag < 0.0 || n <= countsLimit); ++n) {
    step();
    const TachoTelemetry& t = cal->telemetry();
    if (r.revsToFlag < 0.0 && (t.status & (status::kPulseMissing | status::kPulseSpurious)) != 0U) {
      // revolutions of edges from the fault's appearance to the first edge flagged (several
      // revolutions pass in one sample at high speed: the telemetry names the last one)
      const std::uint32_t expected = (bad + c.pulses - 1U) % c.pulses;  // first edge (pulse 1) is index 0
      r.revsToFlag = static_cast<double>(cal->health().firstFaultEdge - seqAtFault) / c.pulses;
      r.indexRight = t.pulseFaultIndex == expected;
    }
    if (n == countsLimit) {
      r.countsFlagged = counts->flagged() != countsFlaggedBefore;
    }
  }
  return r;
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string fmt(const char* f, double v) {  // f is always one of this file's literals
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
#pragma GCC diagnostic pop

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  std::string outDir = ".";
  std::string docPath;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      smoke = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      outDir = argv[++i];
    } else if (std::strcmp(argv[i], "--doc") == 0 && i + 1 < argc) {
      docPath = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--smoke] [--out DIR] [--doc FILE]\nunknown argument '%s'\n", argv[0], argv[i]);
      return 2;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::uint32_t> pulses =
      smoke ? std::vector<std::uint32_t>{18U} : std::vector<std::uint32_t>{18U, 24U, 30U};
  std::vector<std::uint32_t> tss =
      smoke ? std::vector<std::uint32_t>{100'000U} : std::vector<std::uint32_t>{100'000U, 125'000U};
  std::vector<std::uint32_t> thetas =
      smoke ? std::vector<std::uint32_t>{1'000U} : std::vector<std::uint32_t>{0U, 500U, 1'000U};
  const std::uint64_t seeds = smoke ? 2U : 4U;
  const std::vector<double> baseSpeeds =
      smoke ? std::vector<double>{34.0, 123.4, 1234.5}
            : std::vector<double>{1.0,    2.0,         5.0,    10.0,   100.0 / 6.0, 20.0,         100.0 / 3.0, 34.0,
                                  50.0,   200.0 / 3.0, 100.0,  150.0,  200.0,       1000.0 / 3.0, 500.0,       600.0,
                                  1000.0, 1500.0,      2000.0, 3000.0, 4500.0,      6000.0};
  const std::vector<double> nearInt = smoke ? std::vector<double>{} : std::vector<double>{1.003, 1.997, 3.003, 9.997};

  Stat total[3][kEstimators];  // by theta index
  Stat byTheta1[kEstimators];
  std::vector<Run> runs1;  // theta 1 deg, P 18, Ts 0.1: for the speed plot
  bool calAllConverged = true;
  std::uint32_t cases = 0U;
  std::uint64_t falseAlarms = 0U;
  for (std::uint32_t p : pulses) {
    for (std::uint32_t ts : tss) {
      std::vector<double> speeds = baseSpeeds;
      for (double x : nearInt) {
        speeds.push_back(x * 60.0 / (p * ts * 1e-6));  // mcnt_exact within 0.003 of an integer
      }
      for (std::size_t ti = 0; ti < thetas.size(); ++ti) {
        for (double rpm : speeds) {
          Stat perSpeed[kEstimators];
          Run first{};
          for (std::uint64_t seed = 1U; seed <= seeds; ++seed) {
            const Run r = runCase(Case{p, ts, thetas[ti], rpm, seed}, smoke);
            ++cases;
            calAllConverged = calAllConverged && r.calConverged;
            falseAlarms += r.falseAlarms;
            for (int k = 0; k < kEstimators; ++k) {
              total[ti][k].merge(r.st[k]);
              perSpeed[k].merge(r.st[k]);
              if (thetas[ti] == 1'000U) {
                byTheta1[k].merge(r.st[k]);
              }
            }
            first = r;
          }
          if (thetas[ti] == 1'000U && p == 18U && ts == 100'000U) {
            for (int k = 0; k < kEstimators; ++k) {
              first.st[k] = perSpeed[k];
            }
            runs1.push_back(first);
          }
        }
      }
    }
  }
  // speed plot data
  {
    const std::string path = outDir + "/accuracy_speed.dat";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 2;
    }
    std::fprintf(f, "# rpm w1cnt/4 eq30(1+e)w1cnt");
    for (const char* k : kKey) {
      std::fprintf(f, " %s", k);
    }
    std::fprintf(f, "\n");
    std::sort(runs1.begin(), runs1.end(), [](const Run& a, const Run& b) { return a.c.rpm < b.c.rpm; });
    for (const Run& r : runs1) {
      std::fprintf(f, "%.4f %.6f %.6f", r.c.rpm, r.w1 / kW, r.w1 * 1.1);
      for (const Stat& s : r.st) {
        std::fprintf(f, " %.6g", std::max(s.worstRpm, 1e-6));
      }
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  // step response at 33.33 rpm (P 18, Ts 0.1, theta_e 1 deg): 40 -> 33.33 rpm
  const Case stepCase{18U, 100'000U, 1'000U, 40.0, 1U};
  const double w1 = 60.0 / (18 * 0.1);
  const double tol = w1 / 18.0;  // the ideal-tacho accuracy eq 32's window buys at 33.33 rpm
  std::FILE* tf = std::fopen((outDir + "/accuracy_step.dat").c_str(), "w");
  if (tf != nullptr) {
    std::fprintf(tf, "# sample true raw ma4 eq32 oracle cal4 t mt cal1 cal2 cal3\n");
  }
  const StepResult step = stepResponse(stepCase, 100.0 / 3.0, tol, tf);
  falseAlarms += step.falseAlarms;
  if (tf != nullptr) {
    std::fclose(tf);
  }
  // pulse health: every P, Ts, speed above one pulse per sample
  std::uint32_t healthCases = 0U;
  std::uint32_t healthOk = 0U;
  std::uint32_t decidableCases = 0U;  // not a dead pulse with a T^2 >= 1/2
  std::uint32_t decidableOk = 0U;
  double worstRevs = 0.0;
  std::string healthFail;
  const std::vector<double> healthSpeeds =
      smoke ? std::vector<double>{333.0, 3000.0}
            : std::vector<double>{35.0, 40.0, 50.0, 70.0, 100.0, 150.0, 200.0, 333.0, 1000.0, 3000.0, 6000.0};
  std::string healthTable;
  std::uint32_t countsFlagged = 0U;
  std::string undecidedNames;
  for (std::uint32_t p : pulses) {
    for (std::uint32_t ts : tss) {
      // (rpm, acceleration bound): the sweep at the benchmark's bound, and, just above one pulse
      // per sample, the same speed again with a bound that makes the dead pulse decidable
      std::vector<std::pair<double, std::uint32_t>> speedsHere;
      const double slowest = 1.05 * 60.0 / (p * ts * 1e-6);  // just above one pulse per sample
      if (!smoke) {
        if (std::fabs(slowest - healthSpeeds.front()) > 0.5) {
          speedsHere.emplace_back(slowest, kMaxAccelRpmPerSec);
        }
      }
      for (double rpm : healthSpeeds) {
        speedsHere.emplace_back(rpm, kMaxAccelRpmPerSec);
      }
      if (!smoke) {
        // a T^2 = 60 alpha / (P rpm^2); with every gap within 1 +- e a dead pulse is decidable
        // from its two neighbours for a T^2 < 1/(1+e) - (1+e)/2 (1/2 on a uniform wheel,
        // docs/accuracy.md, goal 3): the bound at 90 % of that
        const double e = 2.0 * p / 360.0;  // theta_e 1 deg
        const double crit = 1.0 / (1.0 + e) - (1.0 + e) / 2.0;
        speedsHere.emplace_back(slowest, static_cast<std::uint32_t>(0.9 * crit * p * slowest * slowest / 60.0));
      }
      for (const auto& [rpm, accel] : speedsHere) {
        if (rpm * p * ts * 1e-6 / 60.0 <= 1.0) {
          continue;  // not above one pulse per sample
        }
        // a T^2 (a: the acceleration bound in spacings per period^2, T: one gap in periods):
        // from 1/2 on, a healthy wheel that zig-zags at the bound draws exactly a dead pulse's
        // edges (docs/accuracy.md; test DeadPulseDecidability); no timing check decides.
        const double aT2 = 60.0 * accel / (p * rpm * rpm);
        const bool undecidable = aT2 >= 0.5;
        for (int doubled = 0; doubled < 2; ++doubled) {
          const HealthResult h = healthCase(Case{p, ts, 1'000U, rpm, 3U}, doubled != 0, accel);
          ++healthCases;
          countsFlagged += h.countsFlagged ? 1U : 0U;
          const bool ok = h.revsToFlag >= 0.0 && h.revsToFlag <= 2.0 && h.indexRight;
          healthTable +=
              "| " + std::to_string(p) + " | " + fmt("%.3f", ts * 1e-6) + " | " + fmt("%.1f", rpm) + " | " +
              fmt("%.2f", rpm * p * ts * 1e-6 / 60.0) + " | " + std::to_string(accel) + " | " + fmt("%.2f", aT2) +
              " | " + (doubled ? "doubled" : "dead") + " | " +
              (h.revsToFlag < 0 ? std::string("not within 3") : fmt("%.2f", h.revsToFlag)) + " | " +
              (h.revsToFlag < 0 ? std::string("-") : (h.indexRight ? std::string("yes") : std::string("NO"))) + " | " +
              (ok ? "PASS" : (undecidable && !doubled ? "undecidable" : "FAIL")) + " | " +
              (h.countsFlagged ? "flagged (no index)" : "no") + " |\n";
          healthOk += ok ? 1U : 0U;
          const bool countsAsDecidable = doubled || !undecidable;
          decidableCases += countsAsDecidable ? 1U : 0U;
          decidableOk += (countsAsDecidable && ok) ? 1U : 0U;
          if (countsAsDecidable) {
            worstRevs = std::max(worstRevs, h.revsToFlag < 0 ? 99.0 : h.revsToFlag);
          } else if (!ok) {
            undecidedNames += (undecidedNames.empty() ? "" : ", ") + std::string("P ") + std::to_string(p) + " " +
                              fmt("%.3f", ts * 1e-6) + " s " + fmt("%.1f", rpm) + " rpm";
          }
          if (!ok && countsAsDecidable && healthFail.empty()) {
            healthFail = "P " + std::to_string(p) + ", Ts " + std::to_string(ts) + " us, " + fmt("%.0f", rpm) +
                         " rpm, " + (doubled ? "doubled" : "dead");
          }
        }
      }
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // ---- goals ----
  const bool g1 = byTheta1[Calibrated].worstRatio <= 1.0;
  const double delayRatio3 = static_cast<double>(step.delay[MaEq32]) / std::max(1U, step.delay[kEstimators + 2]);
  const double delayRatio2 = static_cast<double>(step.delay[MaEq32]) / std::max(1U, step.delay[kEstimators + 1]);
  const double delayRatio4 = static_cast<double>(step.delay[MaEq32]) / std::max(1U, step.delay[Calibrated]);
  const bool g2 = delayRatio3 >= 4.0 || delayRatio2 >= 4.0;
  const bool g3 = decidableOk == decidableCases && decidableCases > 0U;
  std::uint64_t outside = 0U;
  for (int t = 0; t < 3; ++t) {
    for (int k = 0; k < kEstimators; ++k) {
      if (k != OracleCounts) {
        outside += total[t][k].outside;
      }
    }
  }
  const bool zeroOutside = outside == 0U && falseAlarms == 0U;

  std::string md;
  auto line = [&md](const std::string& s) { md += s + "\n"; };
  line("## Results" + std::string(smoke ? " (smoke subset)" : ""));
  line("");
  line("Run: " + std::to_string(cases) + " constant-speed cases (P x Ts x theta_e x speed x " + std::to_string(seeds) +
       " misplacement seeds), " + std::to_string(healthCases) + " pulse-health cases, one step response; " +
       fmt("%.1f", secs) + " s on this machine.");
  line("");
  line("### Goals");
  line("");
  line("| goal | measured | result |");
  line("|---|---|---|");
  line(
      "| theta_e = 1 deg: calibrated worst error after convergence within the ideal-tacho bound w_M,1CNT/W (W = 4) | "
      "worst " +
      fmt("%.4f", byTheta1[Calibrated].worstRatio) +
      " of the bound (moving average W = 4: " + fmt("%.3f", byTheta1[Ma4].worstRatio) +
      "; true pattern on counts only: " + fmt("%.3f", byTheta1[OracleCounts].worstRatio) + ") | " +
      (g1 ? "PASS" : "FAIL") + " |");
  line("| 33.33 rpm: eq-32 accuracy (within w_M,1CNT/18 = " + fmt("%.3f", tol) +
       " rpm of the new speed) with >= 4x less delay than the eq-32 window | eq-32 window " +
       std::to_string(step.delay[MaEq32]) +
       " samples; calibrated W = 2: " + std::to_string(step.delay[kEstimators + 1]) + " (" + fmt("%.1f", delayRatio2) +
       "x), W = 3: " + std::to_string(step.delay[kEstimators + 2]) + " (" + fmt("%.1f", delayRatio3) +
       "x), W = 4: " + std::to_string(step.delay[Calibrated]) + " (" + fmt("%.1f", delayRatio4) + "x) | " +
       (g2 ? "PASS" : "FAIL") + " |");
  line(
      "| dead and doubled pulse flagged within two revolutions, any speed above one pulse per sample, with the index "
      "| " +
      std::to_string(healthOk) + " of " + std::to_string(healthCases) + " cases; " + std::to_string(decidableOk) +
      " of the " + std::to_string(decidableCases) +
      " cases a timing check can decide (every doubled pulse; dead pulses where a T^2 < 1/2, including 1.05 pulses "
      "per sample with the bound at 90 % of 1/(1+e) - (1+e)/2), worst " +
      fmt("%.2f", worstRevs) + " revolutions" + (healthFail.empty() ? "" : "; first failure: " + healthFail) + "; " +
      std::to_string(healthCases - decidableCases) + " dead-pulse cases at " + std::to_string(kMaxAccelRpmPerSec) +
      " rpm/s are undecidable (a healthy wheel within the bound draws the same edges)" +
      (undecidedNames.empty() ? "" : ", not flagged with the index: " + undecidedNames) +
      "; the count-only path flagged " + std::to_string(countsFlagged) + " of " + std::to_string(healthCases) +
      " (never with an index) | " + (g3 ? "PASS where decidable; not met as stated where undecidable" : "FAIL") + " |");
  line("| per-step cost O(1) in P and in the window | callgrind, see \"Cost\" below | see below |");
  line("| no sample outside the bound each estimator claims (and no count flagged by the flight monitor) | " +
       std::to_string(outside) + " samples outside; " + std::to_string(falseAlarms) + " counts flagged | " +
       (zeroOutside ? "PASS" : "FAIL") + " |");
  line("");
  line("Every calibrated run converged (all pulses learned) before measurement: " +
       std::string(calAllConverged ? "yes" : "NO") + ".");
  line("");
  const char* thetaLabel[3] = {"0", "0.5", "1"};
  for (std::size_t ti = 0; ti < thetas.size(); ++ti) {
    const std::size_t idx = smoke ? 2U : ti;
    line("### theta_e = " + std::string(thetaLabel[idx]) + " deg, all P, Ts, speeds, seeds");
    line("");
    line(
        "| estimator | worst error, rpm | RMS error, rpm | worst error / (w_M,1CNT / W) | largest claim, rpm | samples "
        "| outside own claim |");
    line("|---|---:|---:|---:|---:|---:|---:|");
    for (int k = 0; k < kEstimators; ++k) {
      const Stat& s = total[ti][k];
      line("| " + std::string(kName[k]) + " | " + fmt("%.4g", s.worstRpm) + " | " + fmt("%.4g", s.rms()) + " | " +
           fmt("%.4f", s.worstRatio) + " | " + fmt("%.4g", s.claimRpm) + " | " + std::to_string(s.n) + " | " +
           (k == OracleCounts ? "(no claim of its own)" : std::to_string(s.outside)) + " |");
    }
    line("");
  }
  line("### Pulse health (theta_e 1 deg, acceleration bound " + std::to_string(kMaxAccelRpmPerSec) +
       " rpm/s; the last row of each P and Ts with a T^2 at 90 % of 1/(1+e) - (1+e)/2)");
  line("");
  line(
      "| P | Ts, s | rpm | pulses per sample | bound, rpm/s | a T^2 | fault | revolutions to flag | index right | "
      "result "
      "| count-only monitor, two revolutions |");
  line("|---:|---:|---:|---:|---:|---:|---|---:|---|---|---|");
  md += healthTable;
  line("");
  line("### Step response, P 18, Ts 0.1 s, theta_e 1 deg: 40 -> 33.33 rpm at " + std::to_string(kMaxAccelRpmPerSec) +
       " rpm/s");
  line("");
  line("Samples from the start of the ramp until the estimate stays within " + fmt("%.3f", tol) +
       " rpm (w_M,1CNT/18) of 33.33 rpm (60 samples observed; 60 = never).");
  line("");
  line("| estimator | delay, samples |");
  line("|---|---:|");
  for (int k = 0; k < kEstimators; ++k) {
    if (k == OracleCounts) {
      continue;
    }
    line("| " + std::string(kName[k]) + " | " + std::to_string(step.delay[k]) + " |");
  }
  for (std::uint32_t w = 1U; w <= 3U; ++w) {
    line("| calibrated (W=" + std::to_string(w) + ") | " + std::to_string(step.delay[kEstimators + w - 1U]) + " |");
  }
  line("");
  if (!docPath.empty()) {
    std::FILE* f = std::fopen(docPath.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", docPath.c_str());
      return 2;
    }
    std::fputs(md.c_str(), f);
    std::fclose(f);
  }
  std::fputs(md.c_str(), stdout);
  // The smoke run checks what it covers: claims, goal 1, health; the full run checks all goals.
  const bool ok = zeroOutside && g1 && g3 && (smoke || g2);
  return ok ? 0 : 1;
}
