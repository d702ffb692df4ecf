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
