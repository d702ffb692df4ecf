// The count-only slip channels' pmfs (src/effects/missed_pulses.cpp, spurious_pulses.cpp): every
// slip equal, to the last bit, to the term-by-term formula (exp of the log-pmf, 0 where it
// underflows), while the terms past the underflow of the tail are not evaluated.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <gtest/gtest.h>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "term_common.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

/// The channel of effect `name` with parameter `key` = `value` (its term kept alive in `term`).
const fx::SlipChannel* channelOf(const char* name, const char* key, const char* value,
                                 std::unique_ptr<fx::ModelTerm>& term) {
  term = an::makeTerm(name);
  EXPECT_EQ(term->setFixed(fx::Params(std::map<std::string, std::string>{{key, value}})), "");
  fx::ModelSlots slots;
  term->contribute(slots);
  EXPECT_EQ(slots.slips.size(), 1U);
  return slots.slips.empty() ? nullptr : slots.slips[0];
}

/// pmf[delta + h] from the channel, and the terms it evaluated (slipPmfTerms()).
std::vector<double> pmfOf(const fx::SlipChannel& ch, std::int64_t m, double ts, int h, std::size_t& terms) {
  std::vector<double> pmf(static_cast<std::size_t>(2 * h + 1), 0.0);
  const std::size_t before = fx::slipPmfTerms().load();
  ch.deltaPmf(m, ts, h, pmf.data());
  terms = fx::slipPmfTerms().load() - before;
  return pmf;
}

void expectSameBits(const std::vector<double>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    std::memcpy(&a, &got[i], sizeof a);
    std::memcpy(&b, &want[i], sizeof b);
    EXPECT_EQ(a, b) << what << ", slip index " << i << ": " << got[i] << " against " << want[i];
  }
}

}  // namespace

// missed_pulses: delta ~ Binomial(m, p), written for delta = 0..min(h, m) (main 64b573b: every one
// of them 3 lgamma and an exp, at 360 pulses a sample the far tail's exp underflowing through
// glibc's slow path). The same values bit for bit; past the mode a term below -750 (exp() of it
// is +0, as is every later term's: the pmf falls from the mode on) ends the evaluation.
TEST(CountSlipPmfs, MissedPulsesEqualsTheBinomialAndStopsWhereItUnderflows) {
  for (const char* p : {"1e-7", "0.001", "0.02", "0.25"}) {
    std::unique_ptr<fx::ModelTerm> term;
    const fx::SlipChannel* ch = channelOf("missed_pulses", "p", p, term);
    ASSERT_NE(ch, nullptr);
    const double pv = std::stod(p);
    for (const std::int64_t m : {std::int64_t{1}, std::int64_t{9}, std::int64_t{360}, std::int64_t{1100}}) {
      for (const int h : {6, 726}) {
        std::size_t terms = 0;
        const std::vector<double> got = pmfOf(*ch, m, 0.1, h, terms);
        std::vector<double> want(got.size(), 0.0);
        std::size_t alive = 0;  // the terms at or above -750, or before the mode
        for (std::int64_t d = 0; d <= h && d <= m; ++d) {
          const double lb = fx::logBinomial(m, d, pv);
          want[static_cast<std::size_t>(h + d)] = std::exp(lb);
          alive += lb >= -750.0 || static_cast<double>(d) <= static_cast<double>(m + 1) * pv ? 1U : 0U;
        }
        const std::string what = std::string("p ") + p + ", m " + std::to_string(m) + ", h " + std::to_string(h);
        expectSameBits(got, want, what);
        EXPECT_LE(terms, alive + 1) << what;
      }
    }
  }
  // at 360 pulses a sample (P 36, 6000 rpm) and p = 0.001 the tail from about 140 lost pulses on is 0
  std::unique_ptr<fx::ModelTerm> term;
  const fx::SlipChannel* ch = channelOf("missed_pulses", "p", "0.001", term);
  std::size_t terms = 0;
  pmfOf(*ch, 360, 0.1, 726, terms);
  EXPECT_LT(terms, 200U) << "terms evaluated of 361";
  std::cout << "binomial, 360 pulses, p 0.001, H 726: " << terms << " terms of 361\n";
}

// spurious_pulses: -delta ~ Poisson(rate Ts), written for -delta = 0..h: the same, the pmf falling
// from its mode rate Ts on.
TEST(CountSlipPmfs, SpuriousPulsesEqualsThePoissonAndStopsWhereItUnderflows) {
  for (const char* rate : {"0.01", "0.5", "100", "3000"}) {
    std::unique_ptr<fx::ModelTerm> term;
    const fx::SlipChannel* ch = channelOf("spurious_pulses", "rate", rate, term);
    ASSERT_NE(ch, nullptr);
    const double mu = std::stod(rate) * 0.1;
    for (const int h : {6, 726}) {
      std::size_t terms = 0;
      const std::vector<double> got = pmfOf(*ch, 360, 0.1, h, terms);
      std::vector<double> want(got.size(), 0.0);
      std::size_t alive = 0;
      for (int k = 0; k <= h; ++k) {
        const double e = -mu + k * std::log(mu) - fx::logGamma(k + 1.0);
        want[static_cast<std::size_t>(h - k)] = std::exp(e);
        alive += e >= -750.0 || static_cast<double>(k) <= mu ? 1U : 0U;
      }
      const std::string what = std::string("rate ") + rate + ", h " + std::to_string(h);
      expectSameBits(got, want, what);
      EXPECT_LE(terms, alive + 1) << what;
    }
  }
  std::unique_ptr<fx::ModelTerm> term;
  const fx::SlipChannel* ch = channelOf("spurious_pulses", "rate", "0.5", term);
  std::size_t terms = 0;
  pmfOf(*ch, 360, 0.1, 726, terms);
  EXPECT_LT(terms, 200U) << "terms evaluated of 727";
  std::cout << "Poisson, rate Ts 0.05, H 726: " << terms << " terms of 727\n";
}
