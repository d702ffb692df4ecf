// A candidate's claims against the log (claim_checks.hpp, term_slots.hpp): a slip channel that
// calls its slips random is rejected when they follow one pulse, and kept when they are random.
// The logs are written here (a wheel at constant speed, pulses at whole multiples of the spacing,
// one pulse that sometimes counts twice), not by the simulator; 2 000 samples, about a second.
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "claim_checks.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"
#include "term_slots.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr int kP = 18;
constexpr double kRpm = 151.0;
constexpr std::size_t kSamples = 2'000;
constexpr double kTs = 0.1;
constexpr double kPulsesPerSample = kRpm / 60.0 * kP * kTs;  // 4.53

/// kP evenly spaced pulses, the wheel at kRpm from 3.7 deg. An extra count goes with each pass
/// of pulse `chattering` (mod kP) with probability `pChatter` (a magnet that sometimes counts
/// twice), or, when chattering < 0, with each sample with probability `pChatter` (random extra
/// pulses). ref_rpm is the true speed.
an::Observations extraCountLog(int chattering, double pChatter, std::uint64_t seed) {
  an::Observations o;
  o.pulsesPerRev = kP;
  o.tsSec = kTs;
  const double spacing = 360.0 / kP;
  auto passed = [&](std::size_t i) {
    return static_cast<std::int64_t>(std::floor((3.7 + 6.0 * kRpm * kTs * static_cast<double>(i)) / spacing));
  };
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution extra(pChatter);
  for (std::size_t i = 1; i <= kSamples; ++i) {
    std::int64_t c = 0;
    for (std::int64_t j = passed(i - 1) + 1; j <= passed(i); ++j) {
      c += 1 + (chattering >= 0 && j % kP == chattering && extra(rng) ? 1 : 0);
    }
    c += chattering < 0 && extra(rng) ? 1 : 0;
    o.t.push_back(kTs * static_cast<double>(i));
    o.counts.push_back(c);
    o.refRpm.push_back(kRpm);
  }
  return o;
}

/// The paper model with `effect` added, fitted to obs, and its claims checked.
an::Candidate checked(const an::Observations& obs, const std::string& effect) {
  an::Engine eng(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(fx::findEffect(effect)->makeTerm());
  eng.setTerms(std::move(terms));
  eng.fitAll();
  an::Evaluation ev = eng.evaluate(true);
  an::Candidate c;
  c.effect = effect;
  an::checkClaims(eng, ev, c);
  return c;
}

}  // namespace

TEST(ClaimCheck, SpuriousPulsesThatFollowOnePulseAreRejected) {
  // pulse 4 of 18 counts twice in 30 % of its passes: about 150 extra counts, every one where
  // pulse 4 passes. spurious_pulses claims them random and not tied to the wheel phase
  const an::Candidate c = checked(extraCountLog(4, 0.3, 3), "spurious_pulses");
  ASSERT_FALSE(c.claimCheck.empty());
  EXPECT_TRUE(c.contradicted) << c.claimCheck;
  EXPECT_NE(c.claimCheck.find("CONTRADICTED"), std::string::npos) << c.claimCheck;
  EXPECT_NE(c.claimCheck.find("follow pulse 4"), std::string::npos) << c.claimCheck;
  EXPECT_NE(c.claimCheck.find("so spurious_pulses is not accepted"), std::string::npos) << c.claimCheck;
  // the count residual this channel leaves is tied to the wheel phase too: a random channel
  // cannot leave that
  EXPECT_NE(c.claimCheck.find("the count residual left is tied to the wheel phase"), std::string::npos) << c.claimCheck;
  EXPECT_NE(c.claimCheck.find("the slips are tied to the wheel phase"), std::string::npos) << c.claimCheck;
  // every slip falls where pulse 4 passes: the rate elsewhere is zero, so the evidence says so
  // rather than a ratio (it read "0 times as many slips per sample where pulse 4 passes")
  EXPECT_EQ(c.claimCheck.find(" 0 times as many"), std::string::npos) << c.claimCheck;
  EXPECT_NE(c.claimCheck.find("none elsewhere"), std::string::npos) << c.claimCheck;
}

TEST(ClaimCheck, RandomSpuriousPulsesAreConsistentWithTheClaim) {
  // as many extra counts, at random samples: the same channel's claim holds
  const an::Candidate c = checked(extraCountLog(-1, 0.3 * kPulsesPerSample / kP, 3), "spurious_pulses");
  ASSERT_FALSE(c.claimCheck.empty());
  EXPECT_FALSE(c.contradicted) << c.claimCheck;
  EXPECT_NE(c.claimCheck.find("consistent with the claim"), std::string::npos) << c.claimCheck;
  // the slips' own tests ran (enough slips to say where they fall)
  EXPECT_NE(c.claimCheck.find("by wheel phase (pulse at the sample's end)"), std::string::npos) << c.claimCheck;
}

TEST(ClaimCheck, AnEffectThatMakesNoClaimIsNotChecked) {
  // nonuniformity places the pulses: it claims nothing random, so nothing is tested
  const an::Candidate c = checked(extraCountLog(4, 0.3, 3), "nonuniformity");
  EXPECT_TRUE(c.claimCheck.empty()) << c.claimCheck;
  EXPECT_FALSE(c.contradicted);
}

TEST(ClaimCheck, TermSlotsTellTheClaimFromWhatATermContributes) {
  const auto kindOf = [](const std::string& name) { return an::claimKind(*fx::findEffect(name)->makeTerm()); };
  EXPECT_TRUE(kindOf("spurious_pulses").slips);
  EXPECT_FALSE(kindOf("spurious_pulses").jitter);
  EXPECT_TRUE(kindOf("missed_pulses").slips);
  // a jitter claims its noise random once it has one: at sigma 0 it contributes none
  EXPECT_FALSE(kindOf("sampling_jitter").jitter);
  std::string err;
  const auto spec = fx::parseEffectSpec("sampling_jitter:sigma=0.002", err);
  ASSERT_TRUE(spec.has_value()) << err;
  auto jitter = fx::findEffect("sampling_jitter")->makeTerm();
  ASSERT_EQ(jitter->setFixed(spec->params), "");
  EXPECT_TRUE(an::claimKind(*jitter).jitter);
  EXPECT_FALSE(an::claimKind(*jitter).slips);
  EXPECT_FALSE(kindOf("nonuniformity").slips);
  EXPECT_FALSE(kindOf("nonuniformity").jitter);
  // a latch reads the sample's history (scope Sample): its slips are not claimed random
  EXPECT_FALSE(kindOf("freezing_latch").slips);
  EXPECT_TRUE(an::placesPulses(*fx::findEffect("nonuniformity")->makeTerm()));
  EXPECT_FALSE(an::placesPulses(*fx::findEffect("spurious_pulses")->makeTerm()));
}

TEST(ClaimCheck, StructureFigureInWords) {
  an::StructureTest t;
  t.chi2 = 41.234;
  t.dof = 17;
  t.pValue = 0.00123;
  EXPECT_EQ(an::structureFigure(t), "chi-square 41.2 on 17 dof, p = 0.00123");
}
