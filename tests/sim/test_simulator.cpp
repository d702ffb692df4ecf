// The simulator against the model's exact forward model, the two counting paths against each
// other, reproducibility from a seed, planning errors, and the cost of the fast path.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/effects/rng.hpp"
#include "rwtacho/model/forward.hpp"
#include "sim_test_support.hpp"

namespace rwtacho {
namespace {

// A random constant-speed case. Half of the cases are "tie-rich": ideal or integer-degree
// pulses, phase on a pulse, and speeds that turn a whole number of degrees (or revolutions) per
// sample, so pulses fall exactly on sample boundaries as in the paper's tables.
struct Case {
  int pulses;
  double tsSec;
  double rpm;
  double phaseDeg;
  std::vector<double> offsetsDeg;  // empty: ideal
  std::string describe() const {
    std::string s = "P=" + std::to_string(pulses) + " Ts=" + effects::formatReal(tsSec) +
                    " rpm=" + effects::formatReal(rpm) + " phase=" + effects::formatReal(phaseDeg) + " offsets=";
    s += offsetsDeg.empty() ? "ideal" : simtest::joinList(offsetsDeg);
    return s;
  }
};

Case randomCase(effects::Rng& rng, bool tieRich, bool reverse) {
  Case c;
  c.pulses = 8 + static_cast<int>(rng.next() % 57);  // 8..64
  const double spacing = 360.0 / c.pulses;
  if (tieRich) {
    const double tsChoices[] = {0.1, 0.125, 0.05, 0.2};
    c.tsSec = tsChoices[rng.next() % 4];
    // degrees per sample: a whole number of pulse spacings, of degrees, or of revolutions
    const double degPerSample = (rng.next() % 3 == 0)   ? spacing * static_cast<double>(1 + rng.next() % 40)
                                : (rng.next() % 2 == 0) ? static_cast<double>(1 + rng.next() % 700)
                                                        : 360.0 * static_cast<double>(1 + rng.next() % 5);
    c.rpm = degPerSample / (6.0 * c.tsSec);
    c.phaseDeg = spacing * static_cast<double>(rng.next() % static_cast<std::uint64_t>(c.pulses));
    if (rng.next() % 2 == 0) {
      c.offsetsDeg.resize(static_cast<std::size_t>(c.pulses));
      for (double& d : c.offsetsDeg) {
        d = static_cast<double>(static_cast<int>(rng.next() % 5) - 2) * 0.25;  // -0.5..0.5 in quarter degrees
      }
    }
  } else {
    c.tsSec = rng.uniform(0.01, 0.2);
    c.rpm = std::exp(rng.uniform(std::log(0.5), std::log(8000.0)));
    c.phaseDeg = rng.uniform(-720.0, 720.0);
    c.offsetsDeg.resize(static_cast<std::size_t>(c.pulses));
    const double te = rng.uniform(0.0, 0.9 * spacing / 2.0);
    for (double& d : c.offsetsDeg) {
      d = rng.uniform(-te, te);
    }
  }
  if (reverse) {
    c.rpm = -c.rpm;
  }
  return c;
}

sim::SimRequest requestFor(const Case& c, std::size_t samples) {
  sim::SimRequest r = simtest::request(c.pulses, c.tsSec, c.rpm, samples, c.phaseDeg);
  if (!c.offsetsDeg.empty()) {
    simtest::addEffect(r, "nonuniformity", {{"offsets", simtest::joinList(c.offsetsDeg)}});
  }
  return r;
}

model::PulseGeometry geometryOf(const Case& c) {
  model::PulseGeometry g = model::PulseGeometry::ideal(c.pulses);
  if (!c.offsetsDeg.empty()) {
    EXPECT_EQ(model::PulseGeometry::withOffsets(c.offsetsDeg.data(), c.offsetsDeg.size(), g), model::GeometryError::Ok);
  }
  return g;
}

/// The mirror image of a geometry: pulse p -> -p (exactly, on the nanodegree grid).
model::PulseGeometry mirrored(const model::PulseGeometry& g) {
  std::vector<double> pos(static_cast<std::size_t>(g.pulsesPerRev()));
  for (std::size_t i = 0; i < pos.size(); ++i) {
    pos[i] = -static_cast<double>(g.sortedPosition(i)) / static_cast<double>(model::kNdegPerDeg);
  }
  model::PulseGeometry m;
  EXPECT_EQ(model::PulseGeometry::withPositions(pos.data(), pos.size(), m), model::GeometryError::Ok);
  return m;
}

std::vector<std::int64_t> forwardModel(const model::PulseGeometry& g, double startDeg, double rpm, double ts,
                                       std::size_t samples) {
  std::vector<std::int64_t> out(samples);
  model::forwardCounts(g, startDeg, rpm, ts, out.data(), samples);
  return out;
}

constexpr std::size_t kCases = 300;
constexpr std::size_t kSamples = 150;

TEST(SimForwardModel, FastPathEqualsForwardCountsForwardRotation) {
  effects::Rng rng(20240611);
  for (std::size_t i = 0; i < kCases; ++i) {
    const Case c = randomCase(rng, i % 2 == 0, false);
    const sim::SimResult res = simtest::run(requestFor(c, kSamples));
    ASSERT_TRUE(res.fastPath);
    ASSERT_EQ(res.counts, forwardModel(geometryOf(c), c.phaseDeg, c.rpm, c.tsSec, kSamples)) << c.describe();
  }
}

// Reverse rotation away from ties: the model's countBetween and the simulator agree.
TEST(SimForwardModel, FastPathEqualsForwardCountsReverseRotationWithoutTies) {
  effects::Rng rng(77);
  for (std::size_t i = 0; i < kCases; ++i) {
    const Case c = randomCase(rng, false, true);
    const sim::SimResult res = simtest::run(requestFor(c, kSamples));
    ASSERT_EQ(res.counts, forwardModel(geometryOf(c), c.phaseDeg, c.rpm, c.tsSec, kSamples)) << c.describe();
  }
}

// Reverse rotation is forward rotation of the mirrored wheel (p -> -p, phase -> -phase). This
// also fixes the ties: a pulse is counted in the sample in whose interval (tau_(n-1), tau_n] it
// is crossed, in both directions (the count-log contract is a statement about time).
TEST(SimForwardModel, ReverseRotationIsForwardRotationOfTheMirroredWheel) {
  effects::Rng rng(4242);
  for (std::size_t i = 0; i < kCases; ++i) {
    const Case c = randomCase(rng, i % 3 != 0, true);
    const sim::SimResult res = simtest::run(requestFor(c, kSamples));
    ASSERT_TRUE(res.fastPath);
    ASSERT_EQ(res.counts, forwardModel(mirrored(geometryOf(c)), -c.phaseDeg, -c.rpm, c.tsSec, kSamples))
        << c.describe();
  }
}

TEST(SimForwardModel, ReverseAtFiftyRpmIsTheMirrorOfTableTwo) {
  // forward from 0: (0,30] (30,60] ... -> 1,2,1,2. Reverse from 0 through -30, -60, ...: the pulses
  // crossed in each interval are [-30,0), [-60,-30), ... -> -20 | -40 | -80,-60 | ... = 1,2,1,2.
  const sim::SimResult res = simtest::run(simtest::request(18, 0.1, -50.0, 4));
  EXPECT_EQ(res.counts, (std::vector<std::int64_t>{1, 2, 1, 2}));
  EXPECT_EQ(simtest::runEdgePath(simtest::request(18, 0.1, -50.0, 4)).counts, res.counts);
  EXPECT_DOUBLE_EQ(res.refRpm[0], -50.0);
}

TEST(SimEdgePath, EqualsFastPathForRandomAndTieRichCases) {
  effects::Rng rng(99);
  for (std::size_t i = 0; i < kCases; ++i) {
    const Case c = randomCase(rng, i % 2 == 0, i % 4 >= 2);
    const sim::SimRequest r = requestFor(c, kSamples);
    const sim::SimResult fast = simtest::run(r);
    const sim::SimResult edge = simtest::runEdgePath(r);
    ASSERT_TRUE(fast.fastPath);
    ASSERT_EQ(edge.counts, fast.counts) << c.describe();
    ASSERT_EQ(static_cast<std::int64_t>(edge.edges), simtest::sum(edge.counts)) << c.describe();
  }
}

// Sample-clock effects keep the fast path (the wheel is still at constant speed): the two paths
// must still agree count for count.
TEST(SimEdgePath, EqualsFastPathWithSamplingJitterAndClockDrift) {
  effects::Rng rng(5);
  for (std::size_t i = 0; i < 120; ++i) {
    const Case c = randomCase(rng, i % 2 == 0, i % 3 == 0);
    sim::SimRequest r = requestFor(c, kSamples);
    r.setup.seed = 1000 + i;
    simtest::addEffect(r, "clock_drift", {{"ppm", effects::formatReal(rng.uniform(-500.0, 500.0))}});
    simtest::addEffect(r, "sampling_jitter", {{"sigma", effects::formatReal(c.tsSec * rng.uniform(0.0, 0.05))}});
    const sim::SimResult fast = simtest::run(r);
    ASSERT_TRUE(fast.fastPath);
    ASSERT_EQ(simtest::runEdgePath(r).counts, fast.counts) << c.describe();
  }
}

// The edges themselves: each pulse's time is (its angle - phase) / speed, and the pulse number is
// the nominal one even when a misplacement moves pulse 0 below 0 deg (to 359 deg).
TEST(SimEdgeStream, EdgeTimesAndPulseNumbersAtConstantSpeed) {
  const std::vector<double> offsets = {-1.0, 0.5, 0.0, 0.25, -0.75, 0.0};
  sim::SimRequest r = simtest::request(6, 0.1, 100.0, 20, 10.0);  // 600 deg/s, 60 deg spacing
  simtest::addEffect(r, "nonuniformity", {{"offsets", simtest::joinList(offsets)}});
  sim::RunPlan p;
  ASSERT_EQ(sim::plan(r, p), "");
  sim::EdgeStream stream(r, p);
  std::vector<effects::Edge> edges;
  stream.emitUntil(p.sampleTimes.back(), [&](const effects::Edge& e) { edges.push_back(e); });
  // pulse k, revolution m sits at 360 m + 60 k + d_k; from 10 deg at 600 deg/s
  std::size_t checked = 0;
  for (const effects::Edge& e : edges) {
    ASSERT_GE(e.pulse, 0);
    ASSERT_LT(e.pulse, 6);
    const double nominal = 60.0 * e.pulse + offsets[static_cast<std::size_t>(e.pulse)];
    const double rev = std::round((600.0 * e.tSec + 10.0 - nominal) / 360.0);
    const double expectT = (360.0 * rev + nominal - 10.0) / 600.0;
    ASSERT_NEAR(e.tSec, expectT, 1e-12);
    ++checked;
  }
  EXPECT_GE(checked, 20U);  // 20 samples of 60 deg at 60 deg spacing, plus the warm-up period
  for (std::size_t i = 1; i < edges.size(); ++i) {
    ASSERT_GE(edges[i].tSec, edges[i - 1].tSec);
    ASSERT_EQ(edges[i].pulse, (edges[i - 1].pulse + 1) % 6) << "pulses in nominal order";
  }
}

// The observer sees ticks 0..N and, between them, exactly the edges counted in each sample.
class Recorder final : public sim::EdgeObserver {
 public:
  void onEdge(const effects::Edge&) override { ++current; }
  void onTick(std::size_t n, double) override {
    ticks.push_back(n);
    perInterval.push_back(current);
    current = 0;
  }
  std::vector<std::size_t> ticks;
  std::vector<std::int64_t> perInterval;
  std::int64_t current = 0;
};

TEST(SimObserver, SeesEveryTickAndTheCountedEdgesBetweenThem) {
  sim::SimRequest r = simtest::request(18, 0.1, 1234.5, 50, 7.0);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});
  const sim::SimResult fast = simtest::run(r);
  Recorder rec;
  sim::SimResult withObserver;
  ASSERT_EQ(sim::simulate(r, withObserver, &rec), "");
  EXPECT_FALSE(withObserver.fastPath);
  EXPECT_EQ(withObserver.counts, fast.counts);
  ASSERT_EQ(rec.ticks.size(), 51U);
  for (std::size_t n = 0; n <= 50; ++n) {
    EXPECT_EQ(rec.ticks[n], n);
  }
  EXPECT_GT(rec.perInterval[0], 0);  // the warm-up period before tau_0 is shown, not counted
  for (std::size_t n = 1; n <= 50; ++n) {
    EXPECT_EQ(rec.perInterval[n], fast.counts[n - 1]) << "n=" << n;
  }
}

// ------------------------------------------------------------------------------ reproducibility

sim::SimRequest randomEverything(std::uint64_t seed) {
  sim::SimRequest r = simtest::request(18, 0.1, 2345.0, 400, 3.0, seed);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "0.8"}});
  simtest::addEffect(r, "sampling_jitter", {{"sigma", "2e-4"}});
  simtest::addEffect(r, "missed_pulses", {{"p", "0.01"}});
  simtest::addEffect(r, "spurious_pulses", {{"rate", "3"}});
  simtest::addEffect(r, "edge_jitter", {{"sigma", "1e-5"}});
  return r;
}

TEST(SimReproducibility, SameSeedGivesBitIdenticalRuns) {
  const sim::SimResult a = simtest::run(randomEverything(11));
  const sim::SimResult b = simtest::run(randomEverything(11));
  EXPECT_EQ(a.counts, b.counts);
  EXPECT_EQ(a.offsetsDeg, b.offsetsDeg);  // bit for bit (operator== on doubles)
  EXPECT_EQ(a.refRpm, b.refRpm);
  EXPECT_EQ(a.edges, b.edges);
}

TEST(SimReproducibility, DifferentSeedGivesADifferentRun) {
  const sim::SimResult a = simtest::run(randomEverything(11));
  const sim::SimResult b = simtest::run(randomEverything(12));
  EXPECT_NE(a.offsetsDeg, b.offsetsDeg);
  EXPECT_NE(a.counts, b.counts);
}

TEST(SimReproducibility, EachRandomEffectDependsOnTheSeed) {
  const std::pair<const char*, std::map<std::string, std::string>> fx[] = {
      {"nonuniformity", {{"theta_e", "1"}}}, {"sampling_jitter", {{"sigma", "1e-3"}}},
      {"missed_pulses", {{"p", "0.05"}}},    {"spurious_pulses", {{"rate", "5"}}},
      {"edge_jitter", {{"sigma", "1e-4"}}},
  };
  for (const auto& [name, kv] : fx) {
    std::vector<std::int64_t> counts[3];
    for (std::uint64_t seed : {1U, 2U}) {
      sim::SimRequest r = simtest::request(18, 0.1, 3000.0 + 0.37, 300, 1.0, seed);
      simtest::addEffect(r, name, kv);
      counts[seed] = simtest::run(r).counts;
      sim::SimRequest again = r;
      EXPECT_EQ(simtest::run(again).counts, counts[seed]) << name << " not reproducible";
    }
    EXPECT_NE(counts[1], counts[2]) << name << " ignores the seed";
  }
}

// Each effect draws from its own stream: adding one does not change the draws of the others.
TEST(SimReproducibility, AddingAnEffectDoesNotChangeTheOthersDraws) {
  sim::SimRequest a = simtest::request(18, 0.1, 500.0, 200, 0.0, 3);
  simtest::addEffect(a, "nonuniformity", {{"theta_e", "1"}});
  simtest::addEffect(a, "missed_pulses", {{"p", "0.1"}});
  sim::SimRequest b = a;
  simtest::addEffect(b, "counter_width", {{"bits", "3"}});
  sim::SimRequest c = a;
  simtest::addEffect(c, "sampling_jitter", {{"sigma", "0"}});  // draws, but moves nothing
  const sim::SimResult ra = simtest::run(a);
  const sim::SimResult rb = simtest::run(b);
  const sim::SimResult rc = simtest::run(c);
  EXPECT_EQ(ra.offsetsDeg, rb.offsetsDeg);
  EXPECT_EQ(ra.offsetsDeg, rc.offsetsDeg);
  EXPECT_EQ(ra.counts, rc.counts);
  for (std::size_t n = 0; n < ra.counts.size(); ++n) {
    ASSERT_EQ(rb.counts[n], ra.counts[n] % 8);
  }
}

TEST(SimReproducibility, NonuniformityOwnSeedOverridesTheRunSeed) {
  sim::SimRequest a = simtest::request(18, 0.1, 50.0, 10, 0.0, 1);
  simtest::addEffect(a, "nonuniformity", {{"theta_e", "1"}, {"seed", "77"}});
  sim::SimRequest b = a;
  b.setup.seed = 2;
  EXPECT_EQ(simtest::run(a).offsetsDeg, simtest::run(b).offsetsDeg);
}

// ------------------------------------------------------------------------------ planning errors

void expectPlanError(const sim::SimRequest& r, const std::string& needle) {
  const std::string err = simtest::planError(r);
  EXPECT_NE(err.find(needle), std::string::npos)
      << "error was: '" << err << "', expected it to mention '" << needle << "'";
  sim::SimResult res;
  EXPECT_EQ(sim::simulate(r, res), err);
}

TEST(SimPlanErrors, PulsesPerRevBelowOne) {
  expectPlanError(simtest::request(0, 0.1, 50.0, 10), "--pulses-per-rev must be at least 1");
  expectPlanError(simtest::request(-3, 0.1, 50.0, 10), "got -3");
  expectPlanError(simtest::request(1025, 0.1, 50.0, 10), "at most 1024");
}

TEST(SimPlanErrors, SamplePeriodNotPositive) {
  expectPlanError(simtest::request(18, 0.0, 50.0, 10), "--ts must be a positive number of seconds");
  expectPlanError(simtest::request(18, -0.1, 50.0, 10), "--ts must be a positive");
  expectPlanError(simtest::request(18, std::nan(""), 50.0, 10), "--ts must be a positive");
}

TEST(SimPlanErrors, NoSamples) { expectPlanError(simtest::request(18, 0.1, 50.0, 0), "--samples must be"); }

TEST(SimPlanErrors, NonFiniteSpeedOrPhase) {
  expectPlanError(simtest::request(18, 0.1, std::numeric_limits<double>::infinity(), 10), "--rpm must be");
  expectPlanError(simtest::request(18, 0.1, 50.0, 10, 1e300), "--phase must be");
}

TEST(SimPlanErrors, AngleBeyondTheExactRange) {
  // 1e6 rpm for a day: 5e11 deg, far beyond int64 nanodegrees (9.2e9 deg)
  expectPlanError(simtest::request(18, 0.1, 1e6, 864000), "beyond the exact angle range");
  // a day at 10000 rpm (5.2e9 deg) is inside it
  EXPECT_EQ(simtest::planError(simtest::request(18, 0.1, 10000.0, 864000)), "");
}

TEST(SimPlanErrors, SpeedProfileCrossingZero) {
  sim::SimRequest r = simtest::request(18, 0.1, 50.0, 100);
  simtest::addEffect(r, "acceleration", {{"rate", "-10"}});  // 50 rpm -> 0 at 5 s, run is 10 s
  expectPlanError(r, "reaches or crosses 0 rpm");
  sim::SimRequest s = simtest::request(18, 0.1, 50.0, 100);
  simtest::addEffect(s, "acceleration", {{"sine_amp", "60"}, {"sine_period", "2"}});
  expectPlanError(s, "reaches or crosses 0 rpm");
  sim::SimRequest t = simtest::request(18, 0.1, 50.0, 100);
  simtest::addEffect(t, "acceleration", {{"step", "-80"}, {"at", "3"}});
  expectPlanError(t, "reversal is not supported");
}

TEST(SimPlanErrors, NonuniformityThetaEAtLeastOneSpacing) {
  sim::SimRequest r = simtest::request(18, 0.1, 50.0, 10);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "20"}});
  expectPlanError(r, "theta_e must be below one pulse spacing 360/P = 20 deg");
  sim::SimRequest ok = simtest::request(18, 0.1, 50.0, 10);
  simtest::addEffect(ok, "nonuniformity", {{"theta_e", "19.99"}});
  EXPECT_EQ(simtest::planError(ok), "");
}

TEST(SimPlanErrors, WrongNumberOfOffsets) {
  sim::SimRequest r = simtest::request(18, 0.1, 50.0, 10);
  simtest::addEffect(r, "nonuniformity", {{"offsets", "1;-1;0.5"}});
  expectPlanError(r, "3 offsets given for 18 pulses per revolution");
}

TEST(SimPlanErrors, NonuniformityGivenTwice) {
  sim::SimRequest r = simtest::request(18, 0.1, 50.0, 10);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "0.5"}});
  expectPlanError(r, "nonuniformity given twice");
}

TEST(SimPlanErrors, UnknownEffectAndUnknownParameter) {
  const effects::Effect* e = nullptr;
  std::string err = effects::resolve(effects::EffectSpec{"wobble", {}}, e);
  EXPECT_EQ(e, nullptr);
  EXPECT_NE(err.find("unknown effect 'wobble'"), std::string::npos) << err;
  EXPECT_NE(err.find("missed_pulses"), std::string::npos) << "lists the known effects: " << err;
  err = effects::resolve(
      effects::EffectSpec{"missed_pulses", effects::Params(std::map<std::string, std::string>{{"q", "0.1"}})}, e);
  EXPECT_EQ(err, "missed_pulses: unknown parameter 'q' (known: p)");
  err = effects::resolve(
      effects::EffectSpec{"missed_pulses", effects::Params(std::map<std::string, std::string>{{"p", "1.5"}})}, e);
  EXPECT_NE(err.find("out of range 0..1"), std::string::npos) << err;
}

// Reproducer (issue 12): "k=1," was accepted (the empty last item silently dropped) while
// "k=1,,j=2" was an error.
TEST(EffectSpecSyntax, ATrailingCommaIsAnErrorLikeAnEmptyItem) {
  std::string err;
  EXPECT_FALSE(effects::parseEffectSpec("missed_pulses:p=0.1,", err).has_value());
  EXPECT_EQ(err, "effect 'missed_pulses': expected key=value after the last ',' (a trailing comma)");
  EXPECT_FALSE(effects::parseEffectSpec("missed_pulses:p=0.1,,q=1", err).has_value());
  EXPECT_TRUE(effects::parseEffectSpec("missed_pulses:p=0.1", err).has_value());
}

TEST(SimPlanErrors, MissingRequiredParameters) {
  const std::pair<const char*, const char*> required[] = {
      {"nonuniformity", "needs theta_e"}, {"acceleration", "give at least one of"},
      {"speed_ripple", "exactly one of"}, {"sampling_jitter", "needs sigma"},
      {"clock_drift", "needs ppm"},       {"missed_pulses", "needs p"},
      {"spurious_pulses", "needs rate"},  {"edge_jitter", "needs sigma"},
      {"debounce", "needs min_spacing"},  {"counter_width", "needs bits"},
  };
  for (const auto& [name, needle] : required) {
    sim::SimRequest r = simtest::request(18, 0.1, 50.0, 10);
    simtest::addEffect(r, name);
    expectPlanError(r, needle);
  }
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SimPlanErrors, MalformedProfileFile) {
  const std::pair<std::string, std::string> files[] = {
      {"t,rpm\n0,50\n1,abc\n", ":3: expected two numbers 't,rpm'"},
      {"t,rpm\n0,50\n2,60\n1,70\n", ":4: t must increase"},
      {"t,rpm\n", "no data rows"},
      {"", "no data rows"},
      {"0,50\n1\n", ":2: expected two numbers"},
  };
  int i = 0;
  for (const auto& [text, needle] : files) {
    const std::string path = writeTemp("profile" + std::to_string(i++) + ".csv", text);
    sim::SimRequest r = simtest::request(18, 0.1, 50.0, 10);
    simtest::addEffect(r, "acceleration", {{"profile", path}});
    const std::string err = simtest::planError(r);
    EXPECT_NE(err.find("acceleration: profile " + path), std::string::npos) << err;
    EXPECT_NE(err.find(needle), std::string::npos) << "error '" << err << "' should say '" << needle << "'";
  }
  sim::SimRequest r = simtest::request(18, 0.1, 50.0, 10);
  simtest::addEffect(r, "acceleration", {{"profile", "/nonexistent/profile.csv"}});
  EXPECT_NE(simtest::planError(r).find("/nonexistent/profile.csv: cannot open file"), std::string::npos);
}

TEST(SimPlanErrors, ProfileThroughZeroRpm) {
  const std::string path = writeTemp("profile_zero.csv", "t,rpm\n0,100\n0.5,-100\n");
  sim::SimRequest r = simtest::request(18, 0.1, 100.0, 10);
  simtest::addEffect(r, "acceleration", {{"profile", path}});
  expectPlanError(r, "reaches or crosses 0 rpm");
}

// ------------------------------------------------------------------------------ cost

// The fast path does one O(log P) geometry lookup per sample boundary whatever the speed: 100x
// the edges (60 -> 6000 rpm, and 600000 rpm) costs no more lookups and generates no edges.
TEST(SimFastPath, LookupsPerSampleIndependentOfSpeed) {
  for (double rpm : {60.0, 6000.0, 600000.0, -6000.0}) {
    sim::SimRequest r = simtest::request(18, 0.1, rpm, 1000, 1.5);
    simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});
    const sim::SimResult res = simtest::run(r);
    EXPECT_TRUE(res.fastPath) << rpm;
    EXPECT_EQ(res.geometryLookups, 1001U) << rpm;
    EXPECT_EQ(res.edges, 0U) << rpm;
    // and the counts are right: a sample turns rpm*0.6 deg, so the total is the pulses in the span
    const double expected = std::fabs(rpm) * 6.0 * 100.0 / 20.0;  // 100 s
    EXPECT_NEAR(static_cast<double>(simtest::sum(res.counts)), expected, 1.0) << rpm;
  }
}

TEST(SimFastPath, TakenOnlyWithoutEdgeEffectsAndAtConstantSpeed) {
  const std::pair<const char*, std::map<std::string, std::string>> fast[] = {
      {"nonuniformity", {{"theta_e", "1"}}},
      {"sampling_jitter", {{"sigma", "1e-3"}}},
      {"clock_drift", {{"ppm", "100"}}},
      {"counter_width", {{"bits", "8"}}},
  };
  const std::pair<const char*, std::map<std::string, std::string>> slow[] = {
      {"acceleration", {{"rate", "1"}}},    {"speed_ripple", {{"fraction", "0.1"}}},
      {"missed_pulses", {{"p", "0.1"}}},    {"spurious_pulses", {{"rate", "1"}}},
      {"edge_jitter", {{"sigma", "1e-5"}}}, {"debounce", {{"min_spacing", "1e-4"}}},
  };
  for (const auto& [name, kv] : fast) {
    sim::SimRequest r = simtest::request(18, 0.1, 500.0, 10);
    simtest::addEffect(r, name, kv);
    EXPECT_TRUE(simtest::run(r).fastPath) << name;
  }
  for (const auto& [name, kv] : slow) {
    sim::SimRequest r = simtest::request(18, 0.1, 500.0, 10);
    simtest::addEffect(r, name, kv);
    const sim::SimResult res = simtest::run(r);
    EXPECT_FALSE(res.fastPath) << name;
    EXPECT_EQ(res.geometryLookups, 0U) << name;
  }
}

TEST(SimProgress, ReportsIncreasingFractionsEndingAtOne) {
  for (bool edgePath : {false, true}) {
    sim::SimRequest r = simtest::request(18, 0.1, 60.0, 300000);
    r.forceEdgePath = edgePath;
    std::vector<double> seen;
    r.progress = [&seen](double f) { seen.push_back(f); };
    (void)simtest::run(r);
    ASSERT_GE(seen.size(), 2U) << "edge path " << edgePath;
    for (std::size_t i = 1; i < seen.size(); ++i) {
      EXPECT_GE(seen[i], seen[i - 1]);
    }
    EXPECT_GT(seen.front(), 0.0);
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  }
}

TEST(SimStoppedWheel, CountsNothing) {
  const sim::SimResult fast = simtest::run(simtest::request(18, 0.1, 0.0, 20));
  EXPECT_EQ(simtest::sum(fast.counts), 0);
  EXPECT_EQ(simtest::sum(simtest::runEdgePath(simtest::request(18, 0.1, 0.0, 20)).counts), 0);
}

}  // namespace
}  // namespace rwtacho
