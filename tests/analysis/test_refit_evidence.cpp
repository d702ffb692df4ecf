// A screened candidate is refitted on the whole log only when its gain on the screen block is
// evidence for it (refit_evidence.hpp, diagnose.cpp): issue 13, where a debounce that gained
// 1.2 nats on a 5 000-sample block (what one parameter fitted to noise gains) looked like delta BIC
// +449 scaled to 1 000 000 samples, and its refit of the whole log ran for over 20 minutes.
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>

#include "refit_evidence.hpp"
#include "rwtacho/analysis/diagnose.hpp"
#include "test_data_log.hpp"

namespace an = rwtacho::analysis;

TEST(RefitEvidence, TheBlockGainIsTestedAsALikelihoodRatio) {
  const double lnB = std::log(5000.0);
  // 2 G = 10.83 is the chi-square(1) quantile at 0.999: the edge of the evidence
  EXPECT_NEAR(an::blockGainPValue(10.828 - lnB, 1, 5000), 1e-3, 2e-6);
  EXPECT_TRUE(an::blockGainIsEvidence(11.5 - lnB, 1, 5000));
  EXPECT_FALSE(an::blockGainIsEvidence(10.0 - lnB, 1, 5000));
  // the 1 000 000-sample log's debounce: 1.2 nats on the block, delta BIC -6.2 there
  EXPECT_NEAR(an::blockGainPValue(2.4 - lnB, 1, 5000), 0.1213, 1e-3);
  // many parameters fitted to noise gain more: 17 pulse offsets at P = 18 gain 8.5 nats on average
  EXPECT_GT(an::blockGainPValue(17.0 - 17.0 * lnB, 17, 5000), 0.4);
  EXPECT_TRUE(an::blockGainIsEvidence(45.0 - 17.0 * lnB, 17, 5000));
  // no parameter: nothing fitted to noise
  EXPECT_EQ(an::blockGainPValue(0.5, 0, 5000), 0.0);
  EXPECT_EQ(an::blockGainPValue(-0.5, 0, 5000), 1.0);
}

TEST(RefitEvidence, TheAcceptedCandidateIsStillRefittedAndNoNoiseIsAccepted) {
  // a missed-pulse log from the independent generator, screened on a block a tenth of its length:
  // missed_pulses gains far beyond noise on the block and is refitted and accepted; a candidate whose
  // block gain is noise is neither refitted nor accepted
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  opt.maxSteps = 2;
  opt.screenAboveSamples = 1000;
  opt.screenSamples = 200;
  opt.threads = 2;
  const an::Observations o = an::testing::readDataLog("missed_P30_3000rpm_2000.csv");
  ASSERT_FALSE(HasFailure());
  an::AnalysisResult r;
  ASSERT_EQ(an::analyze(o, opt, r), "");
  ASSERT_GE(r.steps.size(), 1U);
  EXPECT_EQ(r.steps[0].added, "missed_pulses");
  int noise = 0;
  for (const an::Step& st : r.steps) {
    for (const an::Candidate& c : st.candidates) {
      if (c.accepted) {
        EXPECT_FALSE(c.screened) << c.effect;  // refitted on the whole log
        EXPECT_FALSE(c.blockNoise) << c.effect;
      }
      if (c.blockNoise) {
        ++noise;
        EXPECT_TRUE(c.screened) << c.effect;  // not refitted
      }
    }
  }
  EXPECT_GE(noise, 1);  // the candidates that gain nothing on the block
}
