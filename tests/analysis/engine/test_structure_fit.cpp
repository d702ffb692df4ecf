// The structure fit (src/analysis/structure_fit.cpp): on a log of a wheel with misplaced pulses
// from a direct count of the pulse positions (not the simulator), the fitted trajectory and
// offsets bracket every boundary, so the model predicts each logged count.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"

namespace an = rwtacho::analysis;

namespace {

constexpr int kP = 18;
const std::vector<double> kOffsets{0.2,  -0.15, 0.1,   0.0,  -0.25, 0.3, 0.05, -0.1, 0.15,
                                   -0.3, 0.25,  -0.05, 0.12, -0.18, 0.0, 0.22, -0.2, 0.08};

/// The number of pulses j (at j + d_(j mod P)) at or below u.
std::int64_t pulsesAt(double u) {
  auto j = static_cast<std::int64_t>(std::floor(u)) + 2;
  while (static_cast<double>(j) + kOffsets[static_cast<std::size_t>(((j % kP) + kP) % kP)] > u) {
    --j;
  }
  return j;
}

an::Observations offsetLog(std::size_t n, bool ref) {
  an::Observations o;
  o.pulsesPerRev = kP;
  o.tsSec = 0.1;
  const double rpm = 317.0;
  const double x = rpm * kP / 60.0 * 0.1;  // 9.51 pulses per sample
  for (std::size_t i = 1; i <= n; ++i) {
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(pulsesAt(0.37 + x * static_cast<double>(i)) - pulsesAt(0.37 + x * static_cast<double>(i - 1)));
    if (ref) {
      o.refRpm.push_back(rpm);
    }
  }
  return o;
}

void expectEveryCountPredicted(bool ref) {
  const an::Observations o = offsetLog(400, ref);
  an::Engine e(o);
  std::vector<std::unique_ptr<rwtacho::effects::ModelTerm>> terms;
  terms.push_back(an::makeTerm("nonuniformity"));
  e.setTerms(std::move(terms));
  e.fitAll();
  const an::Evaluation ev = e.evaluate();
  EXPECT_LT(ev.meanNll, 1e-3) << (ref ? "with" : "without") << " ref";
  EXPECT_EQ(ev.predictedPulses, o.counts);  // each boundary bracketed: every count as logged
  // the offsets are fixed up to a common shift (the phase): compare differences
  const std::vector<double>& d = e.offsets();
  ASSERT_EQ(d.size(), kOffsets.size());
  for (std::size_t k = 1; k < d.size(); ++k) {
    EXPECT_NEAR(d[k] - d[0], kOffsets[k] - kOffsets[0], 0.06) << "pulse " << k;
  }
}

}  // namespace

TEST(StructureFit, OffsetsAndTrajectoryBracketEveryBoundaryWithAReference) { expectEveryCountPredicted(true); }

TEST(StructureFit, OffsetsAndTrajectoryBracketEveryBoundaryWithoutAReference) { expectEveryCountPredicted(false); }
