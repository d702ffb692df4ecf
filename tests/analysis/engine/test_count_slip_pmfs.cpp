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
#include <thread>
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
  const std::size_t before = fx::slipPmfTerms();
  ch.deltaPmf(m, ts, h, pmf.data());
  terms = fx::slipPmfTerms() - before;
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

// The tail cut both channels share (writeFallingPmf(), term_common.hpp; each channel had its own copy
// of the loop): every term up to the first past the mode below kExpUnderflows is evaluated, one
// before the mode is not a stop however small, and the terms after the stop are written +0 without
// being evaluated (here a term after it would be 1), in either direction of the row.
TEST(CountSlipPmfs, TheFallingTailCutStopsAtTheFirstTermPastTheModeThatUnderflows) {
  // log-terms: 0 and 1 below -750 before the mode 1.5, 2 at -10, 3 below -750 past the mode (the
  // stop), then 0 (exp 1) if anything evaluated them
  const std::vector<double> logTerms = {-800.0, -760.0, -10.0, -751.0, 0.0, 0.0};
  for (const int step : {1, -1}) {
    std::vector<double> row(13, 7.0);
    double* const at = row.data() + 6;  // terms i at at[i * step]
    std::vector<int> asked;
    const std::size_t before = fx::slipPmfTerms();
    fx::writeFallingPmf(
        5, 1.5,
        [&](int i) {
          asked.push_back(i);
          return logTerms[static_cast<std::size_t>(i)];
        },
        at, step);
    EXPECT_EQ(asked, (std::vector<int>{0, 1, 2, 3})) << "step " << step;
    EXPECT_EQ(fx::slipPmfTerms() - before, 4U) << "step " << step;
    for (int i = 0; i <= 5; ++i) {
      EXPECT_EQ(at[i * step], i == 2 ? std::exp(-10.0) : 0.0) << "step " << step << ", term " << i;
    }
    for (int i = 6; i >= 1; --i) {  // outside 0..5: left as they were
      EXPECT_EQ(at[-i * step], 7.0) << "step " << step << ", term " << -i;
    }
  }
  // no term past the mode underflows: all evaluated, the counter says so
  std::vector<double> row(4, 7.0);
  const std::size_t before = fx::slipPmfTerms();
  fx::writeFallingPmf(
      3, 0.5, [](int i) { return -static_cast<double>(i); }, row.data(), 1);
  EXPECT_EQ(fx::slipPmfTerms() - before, 4U);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(row[static_cast<std::size_t>(i)], std::exp(-static_cast<double>(i)));
  }
}

// The counter of the terms evaluated is the thread's own (it was one atomic that every fit thread
// incremented on the pmfs' path): a pmf computed on another thread counts there, not here.
TEST(CountSlipPmfs, TheTermCounterIsEachThreadsOwn) {
  std::unique_ptr<fx::ModelTerm> term;
  const fx::SlipChannel* ch = channelOf("missed_pulses", "p", "0.001", term);
  ASSERT_NE(ch, nullptr);
  const std::size_t here = fx::slipPmfTerms();
  std::size_t there = 0;
  std::thread other([&] {
    std::size_t terms = 0;
    pmfOf(*ch, 360, 0.1, 726, terms);
    there = terms;
  });
  other.join();
  EXPECT_GT(there, 0U);
  EXPECT_EQ(fx::slipPmfTerms(), here) << "the other thread's " << there << " terms counted on this one";
  std::size_t terms = 0;
  pmfOf(*ch, 360, 0.1, 726, terms);
  EXPECT_EQ(terms, there);
}
