// The screen block of a long log (screen_block.hpp): where the candidates are tried first, and
// their figure there put on the whole log's scale. Hand-made evaluations, no fit: milliseconds.
#include <cmath>
#include <cstddef>
#include <gtest/gtest.h>
#include <vector>

#include "screen_block.hpp"

namespace an = rwtacho::analysis;

namespace {

/// An evaluation of `n` samples, each with error `nll` and (when `entropy` >= 0) that own entropy.
an::Evaluation flat(std::size_t n, double nll, double entropy = -1.0) {
  an::Evaluation ev;
  ev.nll.assign(n, nll);
  if (entropy >= 0.0) {
    ev.entropy.assign(n, entropy);
  }
  return ev;
}

}  // namespace

TEST(ScreenBlock, TheCentreWhenTheModelFailsThere) {
  // 0.05 nats per sample everywhere: above the failure threshold (0.01) in every block
  EXPECT_EQ(an::screenBlockStart(flat(100, 0.05), 0, 100, 20), 40U);
  // within a sub-range: the centre of [10, 90)
  EXPECT_EQ(an::screenBlockStart(flat(100, 0.05), 10, 80, 20), 40U);
}

TEST(ScreenBlock, PicksTheFailingBlockWhenTheCentreIsClean) {
  // a rare failure: five samples outside the predicted set at 70..74, the rest exact
  an::Evaluation ev = flat(100, 0.0);
  for (std::size_t i = 70; i < 75; ++i) {
    ev.nll[i] = 10.0;
  }
  // the first block that holds all five
  EXPECT_EQ(an::screenBlockStart(ev, 0, 100, 20), 55U);
  // within a sub-range [50, 100) of 10-sample blocks: the centre block [70, 80) holds the failure
  EXPECT_EQ(an::screenBlockStart(ev, 50, 50, 10), 70U);
  // failing at 90..92 instead, it is clean: the first block that holds them, as an index into the log
  for (std::size_t i = 70; i < 75; ++i) {
    ev.nll[i] = 0.0;
  }
  for (std::size_t i = 90; i < 93; ++i) {
    ev.nll[i] = 10.0;
  }
  EXPECT_EQ(an::screenBlockStart(ev, 50, 50, 10), 83U);
}

TEST(ScreenBlock, TheErrorIsMeasuredAboveTheModelsOwn) {
  // a noisy model at its own floor everywhere (nll = entropy, 2 nats, never outside), and error
  // above its own only at 5..9: that block, not the centre, though every block's nll is large
  an::Evaluation ev = flat(100, 2.0, 2.0);
  for (std::size_t i = 5; i < 10; ++i) {
    ev.entropy[i] = 0.0;
  }
  EXPECT_EQ(an::screenBlockStart(ev, 0, 100, 20), 0U);
  // without the entropy the same nll fails every block: the centre
  an::Evaluation raw = ev;
  raw.entropy.clear();
  EXPECT_EQ(an::screenBlockStart(raw, 0, 100, 20), 40U);
}

TEST(ScreenBlock, OneCountOutsideThePredictedSetIsAFailureOfTheCentre) {
  // the centre has no error above the model's own but one count outside (nll 7 > ln 1000);
  // elsewhere there is more excess: the centre still fails, so it is kept
  an::Evaluation ev = flat(100, 0.0, 0.0);
  ev.nll[50] = 7.0;
  ev.entropy[50] = 7.0;
  for (std::size_t i = 0; i < 20; ++i) {
    ev.nll[i] = 0.5;
  }
  EXPECT_EQ(an::screenBlockStart(ev, 0, 100, 20), 40U);
  ev.nll[50] = 6.0;  // inside the predicted set: the centre is clean, the block with the excess wins
  ev.entropy[50] = 6.0;
  EXPECT_EQ(an::screenBlockStart(ev, 0, 100, 20), 0U);
}

TEST(ScreenBlock, TheCentreWhenThereIsNoChoice) {
  an::Evaluation ev = flat(100, 0.0);
  ev.nll[3] = 10.0;
  EXPECT_EQ(an::screenBlockStart(ev, 0, 100, 100), 0U);  // the block is the whole span
  EXPECT_EQ(an::screenBlockStart(ev, 0, 100, 200), 0U);
  EXPECT_EQ(an::screenBlockStart(flat(50, 0.0), 0, 100, 20), 40U);  // no per-sample error for the span
}

TEST(ScreenBlock, ScaledDeltaBicIsTheBlocksGainPerSampleOnTheWholeLog) {
  // a gain of G = 10 nats on a block of B = 1 000 samples, k = 2 parameters: delta BIC there is
  // 2 G - k ln B; on N = 20 000 samples the same gain per sample is 2 G N / B - k ln N
  const double k = 2.0;
  const double onBlock = 20.0 - k * std::log(1000.0);
  EXPECT_NEAR(an::scaleScreenedDeltaBic(onBlock, 2, 1000, 20'000), 400.0 - k * std::log(20'000.0), 1e-9);
  // without parameters it scales with the length alone
  EXPECT_NEAR(an::scaleScreenedDeltaBic(30.0, 0, 1000, 20'000), 600.0, 1e-9);
  // no gain on the block (its delta BIC is the penalty there): the whole log's penalty
  EXPECT_NEAR(an::scaleScreenedDeltaBic(-std::log(1000.0), 1, 1000, 20'000), -std::log(20'000.0), 1e-9);
  // a loss on the block is a loss 20 times as large
  EXPECT_NEAR(an::scaleScreenedDeltaBic(-10.0, 1, 1000, 20'000), (-10.0 + std::log(1000.0)) * 20.0 - std::log(20'000.0),
              1e-9);
  // the block is the whole log: unchanged
  EXPECT_NEAR(an::scaleScreenedDeltaBic(12.5, 3, 5000, 5000), 12.5, 1e-9);
}
