// The engine's forward pass against brute-force enumeration (issue 13): on a tiny log the
// likelihood of the counts is the sum, over every sequence of true pulse indices A_0..A_N, of
// P(A_0) prod_n P(A_n | u_n) P(c_n | A_n - A_(n-1)); the engine's windowed forward algorithm must
// give the same number up to what its window and floors drop (bounded here by 1e-4 nats).
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

#include "brute_force_likelihood.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

using an::test::kFloor;
using an::test::kFloorSlips;
using an::test::logBinomialPmf;

std::unique_ptr<fx::ModelTerm> fixedTerm(const std::string& text) {
  std::string err;
  auto spec = fx::parseEffectSpec(text, err);
  auto t = an::makeTerm(spec->name);
  EXPECT_EQ(t->setFixed(spec->params), "");
  return t;
}

/// A tiny log with ref_rpm: an ideal 47 rpm wheel, P = 18, Ts = 0.1 s, one pulse dropped.
an::Observations tinyLog() {
  an::Observations o;
  o.pulsesPerRev = 18;
  o.tsSec = 0.1;
  const double spacing = 360.0 / 18;
  for (int n = 1; n <= 5; ++n) {
    const double a0 = 5.0 + 47.0 * 6.0 * 0.1 * (n - 1);
    const double a1 = 5.0 + 47.0 * 6.0 * 0.1 * n;
    auto c = static_cast<std::int64_t>(std::floor(a1 / spacing) - std::floor(a0 / spacing));
    if (n == 3 && c > 0) {
      --c;
    }
    o.t.push_back(0.1 * n);
    o.counts.push_back(c);
    o.refRpm.push_back(47.0);
  }
  return o;
}

/// P(delta | m true pulses) of missed_pulses with probability p, with the engine's slip floors.
double slip(std::int64_t m, std::int64_t delta, double p) {
  double pm = 0.0;
  if (delta >= 0 && delta <= m) {
    pm = m > 0 ? std::exp(logBinomialPmf(m, delta, p)) : (delta == 0 ? 1.0 : 0.0);
  }
  const double keep = 1.0 - kFloor * 2.0 * kFloorSlips;
  const bool floored = delta != 0 && std::abs(delta) <= kFloorSlips;
  return keep * pm + (floored ? kFloor : 0.0);
}

}  // namespace

TEST(ForwardPass, EqualsBruteForceEnumerationOnATinyLog) {
  const an::Observations obs = tinyLog();
  const double p = 0.05;
  an::Engine e(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(fixedTerm("missed_pulses:p=0.05"));
  e.setTerms(std::move(terms));
  e.fitAll();
  const double engineLl = e.logLikelihood();
  const std::vector<double>& u = e.trajectory();
  ASSERT_EQ(u.size(), obs.size() + 1);  // one segment: a start boundary and one per sample
  for (double d : e.offsets()) {
    ASSERT_EQ(d, 0.0);  // an ideal tacho: pulse j at j, A(u) = floor(u)
  }
  // deterministic emission: A_n = floor(u_n), anything else has the floor probability
  const std::size_t b = u.size();
  std::vector<std::int64_t> pred(b);
  for (std::size_t i = 0; i < b; ++i) {
    pred[i] = static_cast<std::int64_t>(std::floor(u[i]));
  }
  const double total = an::test::enumeratedLikelihood(
      pred, obs.counts, [p](std::int64_t, std::int64_t m, std::int64_t delta) { return slip(m, delta, p); });
  ASSERT_GT(total, 0.0);
  EXPECT_NEAR(engineLl, std::log(total), 1e-4) << "engine " << engineLl << ", enumeration " << std::log(total);
  // and the dropped pulse is what costs: the likelihood is far below that of the ideal counts
  EXPECT_LT(engineLl, std::log(p) + 1.0);
}

TEST(ForwardPass, AcrossAGapEqualsTheEnumerationWithTheGapsCountUnobserved) {
  // eight samples of the ideal 47 rpm wheel with samples 4 and 5 lost: no count links the two
  // segments, so the enumeration has no factor for the gap, and the pulse index after it is tied
  // to the (continuous) trajectory by the emission alone. The engine starts the second segment
  // from the emission at its first boundary; that is this enumeration, not an approximation of it
  an::Observations all = tinyLog();
  for (int n = 6; n <= 8; ++n) {
    const double a0 = 5.0 + 47.0 * 6.0 * 0.1 * (n - 1);
    const double a1 = 5.0 + 47.0 * 6.0 * 0.1 * n;
    all.t.push_back(0.1 * n);
    all.counts.push_back(static_cast<std::int64_t>(std::floor(a1 / 20.0) - std::floor(a0 / 20.0)));
    all.refRpm.push_back(47.0);
  }
  an::Observations obs;
  obs.pulsesPerRev = all.pulsesPerRev;
  obs.tsSec = all.tsSec;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i != 3 && i != 4) {
      obs.t.push_back(all.t[i]);
      obs.counts.push_back(all.counts[i]);
      obs.refRpm.push_back(all.refRpm[i]);
    }
  }
  const double p = 0.05;
  an::Engine e(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(fixedTerm("missed_pulses:p=0.05"));
  e.setTerms(std::move(terms));
  e.fitAll();
  const double engineLl = e.logLikelihood();
  const std::vector<double>& u = e.trajectory();
  ASSERT_EQ(u.size(), obs.size() + 2);  // two segments: a start boundary each, one per sample
  const auto slipP = [p](std::int64_t, std::int64_t m, std::int64_t delta) { return slip(m, delta, p); };
  double ll = 0.0;
  // segment 1: boundaries 0..3 (samples 1..3); segment 2: boundaries 4..7 (samples 6..8)
  for (std::size_t seg = 0; seg < 2; ++seg) {
    std::vector<std::int64_t> pred;
    for (std::size_t b = 4 * seg; b < 4 * seg + 4; ++b) {
      pred.push_back(static_cast<std::int64_t>(std::floor(u[b])));
    }
    const std::vector<std::int64_t> counts(obs.counts.begin() + static_cast<std::ptrdiff_t>(3 * seg),
                                           obs.counts.begin() + static_cast<std::ptrdiff_t>(3 * seg + 3));
    const double total = an::test::enumeratedLikelihood(pred, counts, slipP);
    ASSERT_GT(total, 0.0);
    ll += std::log(total);
  }
  EXPECT_NEAR(engineLl, ll, 1e-4) << "engine " << engineLl << ", enumeration " << ll;
  // the trajectory runs across the gap: the reference's integral, so u advances by the gap's
  // 0.2 s of 47 rpm between the last boundary before it and the first after
  EXPECT_NEAR(u[4] - u[3], 47.0 * 18.0 / 60.0 * 0.2, 1e-9);
}
