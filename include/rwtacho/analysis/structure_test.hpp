// Statistical tests of "no structure" behind LOCATE's words and the candidates' claims: is the
// error (or are the slips on the most likely path) spread evenly over a breakdown of the log?
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rwtacho::analysis {

/// A breakdown's test result. Significance threshold: kStructurePValue.
struct StructureTest {
  std::string breakdown;  ///< "time", "speed", "wheel phase", "phi_rem", ...
  bool tested = false;    ///< false: fewer than two populated bins (nothing to compare)
  double chi2 = 0.0;
  int dof = 0;
  double pValue = 1.0;      ///< P(chi2 this large | no structure)
  bool structured = false;  ///< pValue below kStructurePValue
  /// nats per sample of the error that sits above the breakdown's mean (sum over bins of
  /// samples x max(0, bin mean - mean) / N): how much of the error the structure carries
  double structuredNats = 0.0;
  std::size_t worstBin = 0;  ///< the bin with the highest mean
  double worstMean = 0.0;
  double mean = 0.0;
};

/// Below this p-value a breakdown "shows structure" (one in a thousand by chance per test).
constexpr double kStructurePValue = 1e-3;
/// The usual least expectation per bin for a chi-square test of counts: with fewer events per
/// bin on average its tail is heavier than the chi-square's, and a test of counts is not decisive.
constexpr double kLeastExpectedPerBin = 5.0;
/// A structure that carries less error than this (nats per sample) is reported but does not
/// make a verdict "unexplained": a model can be right and its residual still measurably uneven.
constexpr double kMaterialStructureNats = 0.01;

/// P(X >= chi2) for X chi-square with dof degrees of freedom (the regularized upper incomplete
/// gamma function Q(dof/2, chi2/2)).
double chiSquareSurvival(double chi2, int dof);

/// P(X <= chi2) for X chi-square with dof degrees of freedom (the regularized lower incomplete
/// gamma function P(dof/2, chi2/2)), accurate in the far lower tail (no 1 - Q cancellation there).
double chiSquareCdf(double chi2, int dof);

/// One-way test of x_n (a per-sample error, e.g. nll minus the model's own entropy) against "the
/// same mean in every bin": chi2 = sum_b n_b (mean_b - mean)^2 / var(x), dof = populated bins - 1,
/// asymptotically chi-square when the x_n are independent. bin[n] < 0 leaves sample n out.
StructureTest meanByBinTest(const std::string& breakdown, const std::vector<double>& x, const std::vector<int>& bin,
                            int nBins);

/// Pearson test of observed event counts per sample against their expected counts (e.g. slips on
/// the most likely path against the slip channels' expectation): bins' totals, the expectation
/// scaled to the observed total, chi2 = sum (O - E)^2 / E over bins with E > 0, dof = bins - 1.
/// structured only when the bins expect kLeastExpectedPerBin events or more on average.
StructureTest countsByBinTest(const std::string& breakdown, const std::vector<double>& observed,
                              const std::vector<double>& expected, const std::vector<int>& bin, int nBins);

/// Are events too regular to be random? Random events (any slip channel's claim: independent from
/// sample to sample) scatter about their expectation; a deterministic process (a clock error that
/// adds one pulse every so many samples) spreads them more evenly than chance can. The samples are
/// cut into consecutive blocks in time, as many as give kRegularityEventsPerBlock events each (at
/// least 2, at most kRegularityMaxBlocks); chi2 = sum_b (O_b - E_b)^2 / V_b with E scaled to the
/// observed total and V_b the least variance any random integer count with those means can have
/// (sum of f (1 - f), f the fractional part of each sample's mean: a count with mean 0.3 varies by
/// at least 0.21), so that a channel whose counts vary more than that makes the test only more
/// cautious. pValue is the lower tail P(chi2_(blocks - 1) <= chi2): small when the events are too
/// even; structured when below kStructurePValue.
constexpr double kRegularityEventsPerBlock = kLeastExpectedPerBin;
constexpr int kRegularityMaxBlocks = 20;
StructureTest tooRegularTest(const std::string& breakdown, const std::vector<double>& observed,
                             const std::vector<double>& expected);

/// Are the events tied to one pulse? For each pulse k, a score test of observed - expected events
/// per sample against the number of times pulse k passed in the sample (a slip tied to one mark
/// happens where that mark passes). Returns the strongest pulse's z and its two-sided p-value
/// times P (Bonferroni over the P pulses); rateRatio is the events' rate in samples where the
/// pulse passed more often than its mean against the rest. With expected empty, observed is a
/// residual (e.g. logged minus predicted count) tested against its own mean and variance.
struct PulseTieTest {
  bool tested = false;
  int pulse = -1;
  double z = 0.0;
  double pValue = 1.0;     ///< Bonferroni-corrected
  bool tied = false;       ///< pValue below kStructurePValue
  double rateRatio = 0.0;  ///< events per sample where the pulse passes more often / elsewhere
  int passesHigh = 0;      ///< "more often" means at least this many passes in a sample
  double meanHigh = 0.0;   ///< observed per sample where the pulse passes passesHigh times or more
  double meanLow = 0.0;    ///< and elsewhere
  /// events only: the exact Poisson tail of the events where the pulse passes passesHigh times or
  /// more, times P; tied needs it below kStructurePValue too (the z test's normal tail is too thin
  /// for a few events)
  double exactP = 1.0;
};
PulseTieTest pulseTieTest(const std::vector<double>& observed, const std::vector<double>& expected,
                          const std::vector<std::int64_t>& truePulses, std::int64_t pathStart, int pulsesPerRev);

}  // namespace rwtacho::analysis
