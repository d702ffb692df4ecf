// The engine's forward pass against brute-force enumeration (issue 13): on a tiny log the
// likelihood of the counts is the sum, over every sequence of true pulse indices A_0..A_N, of
// P(A_0) prod_n P(A_n | u_n) P(c_n | A_n - A_(n-1)); the engine's windowed forward algorithm must
// give the same number up to what its window and floors drop (bounded here by 1e-4 nats).
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr double kFloor = 1e-6;  // EngineOptions' emission and slip floors (docs/analysis.md)
constexpr int kFloorSlips = 3;   // an unexplained slip of one to three pulses either way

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

double logBinomialPmf(std::int64_t m, std::int64_t k, double p) {
  return std::lgamma(m + 1.0) - std::lgamma(k + 1.0) - std::lgamma(m - k + 1.0) + k * std::log(p) +
         (m - k) * std::log1p(-p);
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
  constexpr int kReach = 5;  // every A_n within 5 pulses of its prediction
  auto emission = [&](std::size_t i, std::int64_t a) { return a == pred[i] ? 1.0 : kFloor; };
  // P(A_0): the engine normalises the first boundary's emission over its window of 2H+1 states;
  // enumerated here over the same reach, the normalisation differs by O(floor), inside the bound
  double z0 = 0.0;
  for (int k = -kReach; k <= kReach; ++k) {
    z0 += emission(0, pred[0] + k);
  }
  double total = 0.0;
  std::vector<std::int64_t> a(b);
  std::function<void(std::size_t, double)> walk = [&](std::size_t i, double w) {
    if (i == b) {
      total += w;
      return;
    }
    for (int k = -kReach; k <= kReach; ++k) {
      a[i] = pred[i] + k;
      double wi = w * emission(i, a[i]);
      if (i == 0) {
        wi /= z0;
      } else {
        const std::int64_t m = a[i] - a[i - 1];
        if (m < 0) {
          continue;
        }
        wi *= slip(m, m - obs.counts[i - 1], p);
      }
      if (wi > 0.0) {
        walk(i + 1, wi);
      }
    }
  };
  walk(0, 1.0);
  ASSERT_GT(total, 0.0);
  EXPECT_NEAR(engineLl, std::log(total), 1e-4) << "engine " << engineLl << ", enumeration " << std::log(total);
  // and the dropped pulse is what costs: the likelihood is far below that of the ideal counts
  EXPECT_LT(engineLl, std::log(p) + 1.0);
}
