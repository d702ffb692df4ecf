// The emission of the engine's HMM: the distribution of the true pulse index A_b at one boundary
// (sharp, each pulse jittered on its own, or the whole boundary spread), floored.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "engine_impl.hpp"
#include "normal_cdf.hpp"
#include "poisson_binomial.hpp"

namespace rwtacho::analysis {

/// The edge jitter's row against the computation with std::erfc and the full DP: each probability
/// within n kEdgeJitterRowError, n the pulses spread (a per-pulse q error of kFastNormalCdfError,
/// std::erfc's own rounding and 1 / sig for / sig, about 4.5e-16, plus both DPs' rounding; test
/// EmissionTest.EdgeJitterRowIsWithinItsStatedBoundOfTheFullComputation, docs/analysis.md "The model")
constexpr double kEdgeJitterRowError = 1e-15;

/// The edge jitter's rows of one trajectory, unfloored, one per boundary: a pass that asks a
/// boundary for a row inside the one kept (the same u_b and spread, bit for bit) reads it instead of
/// computing it again. Exact: a row's entries depend on u_b, the spread and the pulse positions
/// only, not on the window asked for (poissonBinomialBand() computes each entry of its band as the
/// full DP does), and the floor is applied after. The caller keeps the pulse positions fixed while
/// the rows are kept and calls newTrajectory() before they change (the structure fit: per
/// iteration, for its Viterbi pass and the forward pass after it at the same trajectory, which
/// differ only in their floor and, at a few boundaries, in their window).
struct EdgeRowCache {
  /// Forgets every row (O(1)).
  void newTrajectory() { ++generation_; }
  /// Copies the kept row of boundary b onto e[0..win-1] when it holds lo..lo+win-1 for (ub, sig).
  bool read(std::size_t b, double ub, double sig, std::int64_t lo, int win, double* e) {
    if (b >= gen_.size() || gen_[b] != generation_ || ub_[b] != ub || sig_[b] != sig || lo < lo_[b] ||
        lo + win > lo_[b] + win_[b]) {
      return false;
    }
    const double* v = val_.data() + b * stride_ + static_cast<std::size_t>(lo - lo_[b]);
    std::copy(v, v + win, e);
    ++hits_;
    return true;
  }
  /// Keeps e[0..win-1], the unfloored row of boundary b for lo..lo+win-1, when win is at most the
  /// first window kept (the passes of one structure fit ask for one window: 7 without slip channels).
  void keep(std::size_t b, double ub, double sig, std::int64_t lo, int win, const double* e) {
    if (stride_ == 0 && win > 0 && win <= kMaxStride) {
      stride_ = static_cast<std::size_t>(win);
    }
    if (win <= 0 || static_cast<std::size_t>(win) > stride_) {
      return;
    }
    if (b >= gen_.size()) {
      const std::size_t n = std::max<std::size_t>(b + 1, 2 * gen_.size());
      gen_.resize(n, 0);
      ub_.resize(n, 0.0);
      sig_.resize(n, 0.0);
      lo_.resize(n, 0);
      win_.resize(n, 0);
      val_.resize(n * stride_, 0.0);
    }
    gen_[b] = generation_;
    ub_[b] = ub;
    sig_[b] = sig;
    lo_[b] = lo;
    win_[b] = win;
    std::copy(e, e + win, val_.data() + b * stride_);
  }
  /// Values kept per boundary (0 before the first row): the first window kept.
  std::size_t valuesPerBoundary() const { return stride_; }
  /// Rows read instead of computed, since this cache was made (for tests).
  std::size_t hits() const { return hits_; }

 private:
  static constexpr int kMaxStride = 64;  // a wider window is not kept
  std::size_t stride_ = 0;               // values kept per boundary: the first window kept
  std::uint64_t generation_ = 1;
  std::size_t hits_ = 0;
  std::vector<std::uint64_t> gen_;
  std::vector<double> ub_, sig_;
  std::vector<std::int64_t> lo_;
  std::vector<int> win_;
  std::vector<double> val_;
};

/// The pulses the edge jitter's rows spread on this thread (their Phi evaluated, their DP step
/// taken), since the thread started: for tests.
inline std::size_t& edgeRowPulsesSpread() {
  thread_local std::size_t n = 0;
  return n;
}

/// The bin edges whose Phi the sampling jitter's rows asked std::erfc for on this thread (for tests).
inline std::size_t& wholeRowEdgesEvaluated() {
  thread_local std::size_t n = 0;
  return n;
}

struct Emission {
  const Engine::Impl* m;
  Geometry g;
  const std::vector<double>* u;
  const std::vector<double>* speed;
  double floor;
  double annealSigma = 0.0;      // extra boundary spread (pulse spacings) used only while fitting
  EdgeRowCache* rows = nullptr;  // the edge jitter's rows of this trajectory, kept (none: computed each time)

  /// An edge filter (e.g. a debounce) decides the count: A_b counts the accepted edges, sharp.
  bool filtered() const { return m->slots.edgeFilter != nullptr && !m->acceptedBefore.empty(); }

  /// True when every boundary is sharp: row() then depends on the trajectory only through predicted().
  bool sharp() const {
    return annealSigma <= 0.0 && (filtered() || (m->slots.coherentJitterSec <= 0.0 && m->slots.edgeJitterSec <= 0.0));
  }

  std::int64_t predicted(std::size_t b) const {
    if (filtered()) {
      return m->acceptedBefore[b];
    }
    return g.index((*u)[b]);
  }

  /// The standard deviation of boundary b's spread, pulse spacings (0: sharp, or an edge filter
  /// decides the count): what row() spreads the boundary by.
  double spread(std::size_t b) const {
    if (filtered()) {
      return 0.0;
    }
    const double sigT2 =
        m->slots.coherentJitterSec * m->slots.coherentJitterSec + m->slots.edgeJitterSec * m->slots.edgeJitterSec;
    if (!(sigT2 > 0.0 || annealSigma > 0.0)) {
      return 0.0;
    }
    const double sigModel = std::sqrt(sigT2) * std::fabs((*speed)[b]);
    return std::sqrt(sigModel * sigModel + annealSigma * annealSigma);
  }

  /// An upper bound on every e[i] of row(b): the floor, or the most a single bin between two
  /// neighbouring pulses can hold when the whole boundary is spread (a normal of sigma sig puts at
  /// most erf(w / (2 sqrt 2 sig)) into an interval of width w: the widest bin, centred), or with
  /// each pulse spread on its own the largest probability of the four nearest pulses' count
  /// (edgeModeBound()); 1 otherwise.
  double maxProbability(std::size_t b, double widestBin) const {
    const double sigT2 =
        m->slots.coherentJitterSec * m->slots.coherentJitterSec + m->slots.edgeJitterSec * m->slots.edgeJitterSec;
    if (filtered() || !(sigT2 > 0.0 || annealSigma > 0.0)) {
      return 1.0;
    }
    const double sigModel = std::sqrt(sigT2) * std::fabs((*speed)[b]);
    const double sig = std::sqrt(sigModel * sigModel + annealSigma * annealSigma);
    if (sig < kSharpBoundary) {
      return 1.0;
    }
    if (m->slots.edgeJitterSec > 0.0 && m->slots.coherentJitterSec <= 0.0 && annealSigma <= 0.0) {
      return std::max(std::min(1.0, edgeModeBound((*u)[b], sig)), floor);
    }
    // the same widest bin and spread at every boundary of a line: the last value, kept by the thread
    thread_local double lastArg = std::numeric_limits<double>::quiet_NaN();
    thread_local double lastErf = 0.0;
    const double arg = widestBin / (2.0 * 1.4142135623730951 * sig);
    if (!(arg == lastArg)) {
      lastArg = arg;
      lastErf = std::erf(arg);
    }
    return std::max(std::min(1.0, lastErf), floor);
  }

  /// The edge jitter's row spreads only the pulses within this many sd of u_b: Phi is exactly 1
  /// before (FastNormalCdf), and taken as 0 after (farQ()).
  static constexpr double kFarSd = FastNormalCdf::kRange;

  /// z[i] <= -kFarSd becomes a z whose Phi is exactly 0 without std::erfc (FastNormalCdf's
  /// shortcut): the pulse is taken as not passed, a q error of at most Phi(-9) = 1.1e-19.
  static void farQ(double* z, int n) {
    for (int i = 0; i < n; ++i) {
      z[i] = z[i] <= -kFarSd ? -1e3 : z[i];
    }
  }

  /// Each pulse independently: A = (first - 1) + K, K a sum of independent Bernoulli variables,
  /// so P(K = k) = sum_m P(K_S = m) P(K_rest = k - m) <= max_m P(K_S = m) for any subset S of the
  /// pulses. S: the four nearest u (q as row() computes them, farQ() too), with a relative margin of 1e-12
  /// over the rounding of both DPs.
  double edgeModeBound(double ub, double sig) const {
    const FastNormalCdf& cdf = FastNormalCdf::instance();
    const double invSig = 1.0 / sig;
    const std::int64_t c = g.index(ub);
    double pmf[5] = {1.0, 0.0, 0.0, 0.0, 0.0};
    double qs[4];
    for (int i = 0; i < 4; ++i) {
      qs[i] = (ub - g.pos(c - 1 + i)) * invSig;
    }
    farQ(qs, 4);          // q = 0 more than kFarSd sd after u_b, as row() takes it
    cdf.many(qs, qs, 4);  // the four side by side, bit for bit one by one
    for (int i = 0; i < 4; ++i) {
      const double q = qs[i];
      for (int k = i + 1; k > 0; --k) {
        pmf[k] = pmf[k] * (1.0 - q) + pmf[k - 1] * q;
      }
      pmf[0] *= 1.0 - q;
    }
    return *std::max_element(pmf, pmf + 5) * (1.0 + 1e-12);
  }

  /// e[i] = P(A_b = lo + i), floored, for i = 0..win-1: one pass per boundary.
  void row(std::size_t b, std::int64_t lo, int win, double* e) const {
    const double sigT2 =
        m->slots.coherentJitterSec * m->slots.coherentJitterSec + m->slots.edgeJitterSec * m->slots.edgeJitterSec;
    const double ub = (*u)[b];
    double sig = 0.0;
    if (!filtered() && (sigT2 > 0.0 || annealSigma > 0.0)) {
      const double sigModel = std::sqrt(sigT2) * std::fabs((*speed)[b]);
      sig = std::sqrt(sigModel * sigModel + annealSigma * annealSigma);
    }
    if (sig < kSharpBoundary) {
      const std::int64_t at = predicted(b);
      for (int i = 0; i < win; ++i) {
        e[i] = (lo + i == at) ? 1.0 : floor;
      }
      return;
    }
    if (m->slots.edgeJitterSec > 0.0 && m->slots.coherentJitterSec <= 0.0 && annealSigma <= 0.0) {
      // each pulse independently: A = (first - 1) + (#pulses among first..last whose jittered
      // position is <= u), a Poisson-binomial computed once for the boundary, only on the entries
      // that reach the window (bit for bit the full DP's), with q from the table of FastNormalCdf
      // (within kFastNormalCdfError of Phi: the bound in docs/analysis.md, "The model")
      if (rows != nullptr && rows->read(b, ub, sig, lo, win, e)) {
        for (int i = 0; i < win; ++i) {
          e[i] = std::max(e[i], floor);
        }
        return;
      }
      const auto span = static_cast<std::int64_t>(std::ceil(7.0 * sig)) + 2;
      const std::int64_t c = g.index(ub);
      const std::int64_t first = c - span;
      const auto n = static_cast<int>(2 * span + 1);
      thread_local std::vector<double> q;
      thread_local std::vector<double> scratch;
      q.resize(static_cast<std::size_t>(n));
      const FastNormalCdf& cdf = FastNormalCdf::instance();
      const double invSig = 1.0 / sig;
      std::int64_t k = first % g.P;  // (first + i) mod P, kept as i grows: pos() without a division
      k += k < 0 ? g.P : 0;
      for (int i = 0; i < n; ++i) {
        const double pos = static_cast<double>(first + i) + (*g.d)[static_cast<std::size_t>(k)];
        q[static_cast<std::size_t>(i)] = (ub - pos) * invSig;
        k = k + 1 == g.P ? 0 : k + 1;
      }
      // Only the pulses within kFarSd sd of u_b are spread (issue 13: at the jitter's cold start of
      // 0.1 spacings, 2 of the 7 pulses of a row). Before u_b, Phi(z) = 1 exactly (FastNormalCdf):
      // each such pulse is a step of the DP that moves the distribution up by one, bit for bit
      // (at * 0 + below * 1), so the leading ones are counted into the offset. After it, q = 0
      // instead of Phi(z) <= Phi(-9) = 1.1e-19 (farQ()): a per-pulse q error far inside the row's
      // stated one (kEdgeJitterRowError, test EmissionTest.EdgeJitterRowIsWithinItsStatedBoundOfThe
      // FullComputation against std::erfc), and the trailing ones are steps that change nothing,
      // dropped; the rest is bit for bit the DP over every pulse with those q (test
      // EmissionTest.EdgeJitterRowSpreadsOnlyThePulsesWithinNineSdBitForBit)
      int passed = 0;
      while (passed < n && q[static_cast<std::size_t>(passed)] >= kFarSd) {
        ++passed;
      }
      int spread = n - passed;
      while (spread > 0 && q[static_cast<std::size_t>(passed + spread - 1)] <= -kFarSd) {
        --spread;
      }
      farQ(q.data() + passed, spread);
      cdf.many(q.data() + passed, q.data() + passed, spread);  // q = Phi(z), four at a time
      edgeRowPulsesSpread() += static_cast<std::size_t>(spread);
      const auto kLo = static_cast<int>(lo - (first - 1)) - passed;
      poissonBinomialBand(q.data() + passed, spread, kLo, kLo + win - 1, e, scratch);
      if (rows != nullptr) {
        rows->keep(b, ub, sig, lo, win, e);
      }
      for (int i = 0; i < win; ++i) {
        e[i] = std::max(e[i], floor);
      }
      return;
    }
    // the whole boundary moves: P(pos(a) <= u + noise < pos(a + 1)) = Phi(z_a) - Phi(z_(a+1)),
    // z_a = (u - pos(a)) / sig. A bin whose first edge is kFarSd sd or more after u_b holds less than
    // Phi(-9) < kPhiAtMinus9Bound, below the floor: its entry is the floor, exactly what
    // max(prev - next, floor) gives, so neither Phi is asked for unless the next bin needs it (issue
    // 13: most of a row's edges at the sampling jitter's cold start; bit for bit, test
    // EmissionTest.SamplingJitterRowIsTheOneOfEveryEdgeBitForBit)
    const bool floorAboveTail = floor > kPhiAtMinus9Bound;
    double z = (ub - g.pos(lo)) / sig;
    bool prevFar = floorAboveTail && z <= -kFarSd;  // prev below the floor, not computed
    std::size_t& evaluated = wholeRowEdgesEvaluated();
    auto erfcAsked = [](double x) { return x < kFarSd && -x * 0.70710678118654752 < 28.0 ? 1U : 0U; };
    evaluated += prevFar ? 0U : erfcAsked(z);
    double prev = prevFar ? 0.0 : normalCdfTails(z);
    for (int i = 0; i < win; ++i) {
      z = (ub - g.pos(lo + i + 1)) / sig;
      if (prevFar) {
        e[i] = floor;
        prevFar = z <= -kFarSd;
        evaluated += prevFar ? 0U : erfcAsked(z);
        prev = prevFar ? 0.0 : normalCdfTails(z);
        continue;
      }
      evaluated += erfcAsked(z);
      const double next = normalCdfTails(z);
      e[i] = std::max(prev - next, floor);
      prev = next;
      prevFar = floorAboveTail && z <= -kFarSd;
    }
  }
};

/// The noise floor's range of counts: this many standard deviations of a spread boundary
/// (entropyReach()).
constexpr double kEntropySpreadSd = 10.0;

/// The noise floor's range of logged counts about the logged one, R: c' in [c - R, c + R], R the
/// slips' reach H, or kEntropySpreadSd standard deviations of boundary b's spread (pulse spacings)
/// when that is wider. A count is the difference of two boundaries' pulse indices; the earlier one
/// is pinned by the counts before it, so the count spreads as the later boundary does, and two
/// draws of it lie more than 10 sd apart (sd sqrt 2 sig) with probability 2 Phi(-10 / sqrt 2) =
/// 1.5e-12: the mass the range leaves out, on average over the logged count. With a boundary
/// spread of at most H / 10 spacings the range is H, as it always was. One range for both forward
/// passes' predictive sums (forward_pass.cpp, pulse_forward.cpp).
inline int entropyReach(const Emission& em, std::size_t b, int H) {
  const double sig = em.spread(b);
  const double reach = std::ceil(kEntropySpreadSd * sig);
  return reach > static_cast<double>(H) && reach < 1e6 ? static_cast<int>(reach) : H;
}

}  // namespace rwtacho::analysis
