// The no-reference ranking's bound from a line's first samples (src/analysis/rank_prefix_bound.cpp):
// the most each later sample can add, the bound against the forward pass on the whole block, and
// which lines it rules out against the kept threshold.
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine_fixture.hpp"
#include "forward_thresholds.hpp"
#include "rank_prefix_bound.hpp"
#include "rwtacho/effects/params.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr double kSlipFloor = 1e-6;
constexpr double kX = 45.37;  // pulses a sample (P = 18, 1512 rpm at 0.1 s)
constexpr double kU0 = 0.41;
constexpr std::size_t kN = 64;  // the ranking's short block

/// A 64-sample edge-jitter log without a reference (each pulse's time off by a normal of 0.3
/// spacings), the engine's state for it, and the jitter in the model at that size.
struct RankPrefixTest : ::testing::Test {
  an::Observations obs;
  an::Engine::Impl m;
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  std::vector<double> offsets = std::vector<double>(18, 0.0);
  std::vector<double> u = std::vector<double>(kN + 1, 0.0);
  std::vector<double> speed = std::vector<double>(kN + 1, 0.0);

  RankPrefixTest() {
    const double sd = 0.3;
    std::mt19937 rng(5);
    std::normal_distribution<double> z(0.0, 1.0);
    std::vector<std::int64_t> counts(kN, 0);
    for (auto j = static_cast<std::int64_t>(kU0) - 10; j < static_cast<std::int64_t>(kU0 + kX * kN) + 10; ++j) {
      const double at = static_cast<double>(j) + sd * z(rng);
      const double s = std::ceil((at - kU0) / kX);
      if (s >= 1.0 && s <= static_cast<double>(kN)) {
        ++counts[static_cast<std::size_t>(s) - 1];
      }
    }
    obs.pulsesPerRev = 18;
    obs.tsSec = 0.1;
    obs.counts = counts;
    for (std::size_t n = 1; n <= kN; ++n) {
      obs.t.push_back(0.1 * static_cast<double>(n));
    }
    m = an::test::makeImpl(18, 0.1, kN, counts);
    terms.push_back(an::makeTerm("edge_jitter"));
    EXPECT_EQ(terms.back()->setFixed(
                  fx::Params(std::map<std::string, std::string>{{"sigma", std::to_string(sd / (kX / 0.1))}})),
              "");
  }
  /// The forward pass's log-likelihood of the line on the whole block.
  double wholeBlock(double u0, double x) {
    const an::Emission em = an::layLine(m, terms, obs, offsets, u0, x / 0.1, u, speed);
    an::ForwardOut fo;
    an::runForward(m, em, kSlipFloor, fo);
    return fo.logLik;
  }
  double bound(double u0, double x, std::size_t prefixB, const std::vector<double>& rest) {
    return an::rankLinePrefixBound(m, terms, obs, offsets, u0, x / 0.1, u, speed, kSlipFloor, prefixB, rest);
  }
};

}  // namespace

TEST_F(RankPrefixTest, RestAfterIsTheSumOfTheLogsOfTheLaterSamplesRowSums) {
  an::layLine(m, terms, obs, offsets, kU0, kX / 0.1, u, speed);
  const std::vector<double> rest = an::restAfterSamples(m, kSlipFloor);
  ASSERT_EQ(rest.size(), kN + 1);
  EXPECT_EQ(rest[kN], 0.0);
  std::vector<double> scratch(static_cast<std::size_t>(2 * m.deltaHalf + 1));
  const double* t0 = an::slipPmf(m, 0, kSlipFloor);
  double want = 0.0;
  for (std::size_t s = kN; s-- > 0;) {
    const double* row = an::transitions(m, m.countsEff[s], true, t0, kSlipFloor, scratch);
    double sum = 0.0;
    for (int d = 0; d < 2 * m.deltaHalf + 1; ++d) {
      sum += row[d];
    }
    want += std::max(std::log(sum), std::log(an::kMinSum));
    EXPECT_EQ(rest[s], want) << "sample " << s;
  }
}

TEST_F(RankPrefixTest, ThePrefixesHoldTheirSamplesBeforeTheirLastBoundaryAndNoneOverTwoThirdsOfTheBlock) {
  // boundary 0 starts the segment, sample n ends at boundary n + 1: 16 samples before boundary 17
  EXPECT_EQ(an::rankPrefixBoundaries(m, 16), 18U);
  EXPECT_EQ(an::rankPrefixBoundaries(m, 32), 34U);
  EXPECT_EQ(an::rankPrefixBoundaries(m, 48), 0U);  // 50 of 65 boundaries: not worth a prefix
}

TEST_F(RankPrefixTest, TheBoundIsAtLeastTheLikelihoodOnTheWholeBlockAndTightensWithTheLongerPrefix) {
  an::layLine(m, terms, obs, offsets, kU0, kX / 0.1, u, speed);
  ASSERT_TRUE(an::rankPrefixUsable(m));
  const std::vector<double> rest = an::restAfterSamples(m, kSlipFloor);
  const std::size_t p16 = an::rankPrefixBoundaries(m, 16);
  const std::size_t p32 = an::rankPrefixBoundaries(m, 32);
  int lines = 0;
  for (const double x : {kX, kX + 0.004, kX - 0.03, kX + 0.5, kX - 1.0, kX + 1.0, 44.0}) {
    for (const double u0 : {0.125, 0.375, 0.625, 0.875, kU0}) {
      const double ll = wholeBlock(u0, x);
      const double b16 = bound(u0, x, p16, rest);
      const double b32 = bound(u0, x, p32, rest);
      EXPECT_GE(b16, ll - 1e-9 * (1.0 + std::fabs(ll))) << "x " << x << " u0 " << u0;
      EXPECT_GE(b32, ll - 1e-9 * (1.0 + std::fabs(ll))) << "x " << x << " u0 " << u0;
      EXPECT_LE(b32, b16 + 1e-9 * (1.0 + std::fabs(b16))) << "x " << x << " u0 " << u0;
      ++lines;
    }
  }
  EXPECT_EQ(lines, 35);
}

TEST_F(RankPrefixTest, ALineWhoseBoundIsBelowTheKeptThresholdIsRuledOutTheTrueLineIsNot) {
  an::layLine(m, terms, obs, offsets, kU0, kX / 0.1, u, speed);
  const std::vector<double> rest = an::restAfterSamples(m, kSlipFloor);
  const std::size_t p16 = an::rankPrefixBoundaries(m, 16);
  // the kept threshold: the true line's own likelihood on the block
  const double kept = wholeBlock(kU0, kX);
  ASSERT_GT(kept, -2.0 * static_cast<double>(kN));
  // one pulse a sample too many: 16 samples already cost more than the true line's whole block
  const double wrong = bound(kU0, kX + 1.0, p16, rest);
  EXPECT_TRUE(an::rankPrefixRulesOut(wrong, kept)) << wrong << " against " << kept;
  EXPECT_LT(wholeBlock(kU0, kX + 1.0), kept);
  // the true line is at least its own likelihood: never ruled out against it
  EXPECT_FALSE(an::rankPrefixRulesOut(bound(kU0, kX, p16, rest), kept));
}

TEST(RankPrefixRulesOut, OnlyBelowTheThresholdByMoreThanTheSumsRounding) {
  EXPECT_TRUE(an::rankPrefixRulesOut(-120.0, -100.0));
  EXPECT_FALSE(an::rankPrefixRulesOut(-100.0, -100.0));
  EXPECT_FALSE(an::rankPrefixRulesOut(-80.0, -100.0));
  EXPECT_FALSE(an::rankPrefixRulesOut(-100.0 - 1e-10, -100.0));  // within the rounding margin
  EXPECT_TRUE(an::rankPrefixRulesOut(-100.0 - 1e-6, -100.0));
  EXPECT_TRUE(an::rankPrefixRulesOut(an::kNegInf, -100.0));
}

TEST_F(RankPrefixTest, TheBoundIsOnlyUsedForTheEnginesOwnEmission) {
  an::layLine(m, terms, obs, offsets, kU0, kX / 0.1, u, speed);
  EXPECT_TRUE(an::rankPrefixUsable(m));
  // a debounce accepts an edge by the edges around it: not a sample-by-sample pass of the engine's own
  terms.push_back(an::makeTerm("debounce"));
  EXPECT_EQ(terms.back()->setFixed(fx::Params(std::map<std::string, std::string>{{"min_spacing", "0.0001"}})), "");
  an::layLine(m, terms, obs, offsets, kU0, kX / 0.1, u, speed);
  EXPECT_FALSE(an::rankPrefixUsable(m));
}
