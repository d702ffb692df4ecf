// The initial fits: the counts as the path, the reference phase scan, the progressive spectral start.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <queue>
#include <thread>
#include <vector>

#include "emission.hpp"
#include "engine_impl.hpp"
#include "fit_threads.hpp"
#include "rank_prefix_bound.hpp"
#include "rwtacho/numeric/fft.hpp"

namespace rwtacho::analysis {

namespace {
// referenceStart()'s phase scan runs on at most this many boundaries: the reference and the terms fix
// the rest of the trajectory, and a longer scan costs 64 forward passes per cold start (issue 13)
constexpr std::size_t kReferenceScanBoundaries = 8192;
// progressiveStart()'s ranking of the spectral speeds: its scores, those stopped early, and
// whether it may stop them (setProgressiveRankEarlyStop(), for tests)
std::atomic<std::size_t> gRankScores{0};
std::atomic<std::size_t> gRankScoresStopped{0};
std::atomic<bool> gRankEarlyStop{true};
// the ranking's scores that the bound from their first samples did not rule out (rankLinePrefixBound()):
// scored on the whole short block, or read from the memo
std::atomic<std::size_t> gRankFullScores{0};
// a scan this short is not split in two halves (the copy of the engine's state and the hand-over
// would cost more than the half)
constexpr std::size_t kSplitScanBoundaries = 256;
// phase scans whose second half ran on another thread than the first (referenceScanHalvesElsewhere())
std::atomic<std::size_t> gScanHalvesElsewhere{0};
// A run of scores on one engine between which neither its terms nor its logged counts change (the
// ranking of the spectral speeds, scanSpeeds()): after its first line the rest keep the slots and
// slip tables that line laid (layLine()'s keepTables; issue 13: rebuilding them per score was an
// eighth of the debounce's cold starts, each row computed again as it was). The run's engine
// (this thread's), whether its tables are laid, and whether runs keep them (setScoreRunsKeepTables()).
struct ScoreRun {
  const Engine::Impl* m = nullptr;
  bool laid = false;
};
thread_local ScoreRun tScoreRun;
std::atomic<bool> gScoreRunsKeepTables{true};
// Marks a run of scores on m for the scope (the previous run back after it).
class ScoreRunScope {
 public:
  explicit ScoreRunScope(const Engine::Impl& m) : saved_(tScoreRun) { tScoreRun = ScoreRun{&m, false}; }
  ~ScoreRunScope() { tScoreRun = saved_; }
  ScoreRunScope(const ScoreRunScope&) = delete;
  ScoreRunScope& operator=(const ScoreRunScope&) = delete;

 private:
  ScoreRun saved_;
};
/// Whether a line laid on m inside its run may keep the tables the run's first line laid.
bool keepRunTables(const Engine::Impl& m) {
  return gScoreRunsKeepTables.load(std::memory_order_relaxed) && tScoreRun.m == &m && tScoreRun.laid;
}
/// A line was laid on m in full: the rest of m's run may keep its tables.
void runTablesLaid(const Engine::Impl& m) {
  if (tScoreRun.m == &m) {
    tScoreRun.laid = true;
  }
}

// progressiveStart(): the spectral speeds whose best likelihood on a block is this close (nats) to
// the best speed's stay alive for the next, longer block; less than one parameter's BIC charge on
// the first block (0.5 ln 256 = 2.8 nats): a difference the block cannot be said to show
constexpr double kStartAliveNats = 2.0;

}  // namespace

void initialPath(Engine::Impl& m) {
  // cumulative observed counts, with each segment's start at its expected pulse index
  m.path.assign(m.nBoundaries, 0);
  std::int64_t a = 0;
  std::size_t sample = 0;
  double rate = 0.0;  // pulses per second, for gaps
  {
    std::int64_t sum = 0;
    for (auto c : m.countsEff) {
      sum += c;
    }
    rate = static_cast<double>(sum) / (static_cast<double>(std::max<std::size_t>(m.nSamples, 1)) * m.ts);
  }
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (m.isReset[b] != 0) {
      if (b > 0) {
        a += static_cast<std::int64_t>(std::llround(rate * (m.tB[b] - m.tB[b - 1])));
      }
    } else {
      a += m.countsEff[sample++];
    }
    m.path[b] = a;
  }
}

/// What a forward pass under a sharp emission reads of the trajectory on the first m.nBoundaries
/// boundaries: the predicted pulse index at each, and the logged counts as unwrapped against it.
static void phaseKey(const Engine::Impl& m, const Emission& em, std::vector<std::int64_t>& key) {
  key.clear();
  std::size_t samples = 0;
  // the pass is the same for indices all moved by one constant, unless a slip channel depends on
  // which pulses pass (their index)
  const std::int64_t origin = m.pulseSlips.active() || m.nBoundaries == 0 ? 0 : em.predicted(0);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    key.push_back(em.predicted(b) - origin);
    samples += m.isReset[b] == 0 ? 1U : 0U;
  }
  if (m.slots.counter != nullptr) {
    key.insert(key.end(), m.countsEff.begin(), m.countsEff.begin() + static_cast<std::ptrdiff_t>(samples));
  }
}

std::size_t referenceScanHalvesElsewhere() { return gScanHalvesElsewhere.load(); }

std::size_t progressiveRankScores() { return gRankScores.load(); }
std::size_t progressiveRankScoresStopped() { return gRankScoresStopped.load(); }
std::size_t progressiveRankFullScores() { return gRankFullScores.load(); }
void setProgressiveRankEarlyStop(bool on) { gRankEarlyStop.store(on); }
void setScoreRunsKeepTables(bool on) { gScoreRunsKeepTables.store(on); }

void Engine::referenceStart() {
  // the reference fixes the trajectory but for its phase: take the best of 32 phases (the raw
  // cumulative count would drift with every missed or spurious pulse)
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  Geometry g{&offsets_, m.P};
  prepareSlips(m);
  // the reference plus the terms' current (or fixed) contributions, without the phase: a term
  // whose trajectory shift is being scanned (a clock drift, a speed offset) is then started
  // where its value puts it, not where the bare reference does
  std::vector<double> base = u_.size() == m.nBoundaries ? u_ : m.refBase;
  {
    const Design d = layout(m);
    if (static_cast<int>(m.theta.size()) == d.nCols) {
      const double phase = d.nAffine >= 1 ? m.theta[0] : 0.0;
      if (d.nAffine >= 1) {
        m.theta[0] = 0.0;
      }
      const double shift = m.uShift;
      m.uShift = 0.0;
      computeTrajectory(m, d, base, speed_);
      m.uShift = shift;
      if (d.nAffine >= 1) {
        m.theta[0] = phase;
      }
    } else {
      base = m.refBase;
    }
  }
  double bestLl = kNegInf;
  double bestPhase = 0.0;
  // the phase is scanned on the first kReferenceScanBoundaries boundaries (the reference and the
  // terms fix the rest of the trajectory; the structure fit then refines it on the whole log)
  const std::size_t allBoundaries = m.nBoundaries;
  m.nBoundaries = std::min(allBoundaries, kReferenceScanBoundaries);
  // The result is the first of the best phases in scan order (32 coarse, then 32 fine about the
  // best coarse one). Two things make it cheaper without changing it:
  //  * the coarse phase nearest to where the trajectory was before (a restart's previous fit) runs
  //    first: its likelihood lets the early stop (ForwardOut::abandonBelow) end the others sooner;
  //    a later phase of equal likelihood that comes first in scan order still wins the tie;
  //  * with sharp boundaries the forward pass reads the trajectory only through the pulse index it
  //    predicts at each boundary (and the counts unwrapped against it): a phase that predicts the
  //    same as one already run has the same likelihood and is not run again.
  int probe = 0;
  if (!u_.empty() && u_.size() == base.size()) {
    const double was = u_[0] - base[0];
    probe = static_cast<int>(std::lround((was - std::floor(was)) * 32.0)) % 32;
  }
  struct Scanned {
    std::vector<std::int64_t> key;
    double ll;
  };
  std::vector<Scanned> scanned;
  std::vector<std::int64_t> key;
  int bestPos = 64;
  // A spread boundary (a jitter) makes every pass read the trajectory itself, not only the indices
  // it predicts: no pass is the same as another, and the 64 passes are the cost of a cold start
  // (issue 13: under an accepted wide edge jitter, clock drift's ten starts' scans were 37 % of the
  // 20 000-sample jitter case's CPU, in its longest job). Inside the fit threads the passes then
  // run two at a time, the second on its own copy of the engine's state and on a free thread when
  // there is one (runBeside()), with the result of one after the other:
  //  * each pass's likelihood is its own: the early stop only ends a pass that cannot reach the best
  //    before the pair (which cannot win, nor would it one after the other);
  //  * the best is updated pass by pass in scan order, as one after the other;
  //  * a fine phase is placed about the best so far: when the first of a pair moves the best, the
  //    second's phase was not the one the scan places there, and it runs again from the new best.
  const bool sharpScan =
      m.slots.edgeFilter != nullptr || (m.slots.coherentJitterSec <= 0.0 && m.slots.edgeJitterSec <= 0.0);
  const bool splitScan = !sharpScan && m.slots.counter == nullptr && !m.pulseSlips.active() &&
                         m.nBoundaries >= kSplitScanBoundaries && besideCanRunElsewhere();
  // one pass: the phase ph laid on the trajectory, what the emission reads derived from it
  auto setPhase = [&](Impl& mm, std::vector<double>& uu, std::vector<double>& ss, double ph) {
    for (std::size_t b = 0; b < mm.nBoundaries; ++b) {
      uu[b] = base[b] + ph;
    }
    deriveFromTrajectory(mm, obs_, g, uu, ss);
  };
  auto forward = [&](Impl& mm, const Emission& em, double below) {
    ForwardOut fo;
    fo.abandonBelow = below;  // only a better phase matters
    runForward(mm, em, opt_.slipFloor, fo);
    return fo.logLik;
  };
  auto place = [&](int pass, int k, double& ph) {
    // coarse: the probe first, then the others in order; fine: in order, about the best so far
    const int i = pass == 1 ? k : (k == 0 ? probe : (k <= probe ? k - 1 : k));
    ph = pass == 0 ? i / 32.0 : bestPhase + (i - 16) / 512.0;
    return 32 * pass + i;
  };
  auto update = [&](double ll, int pos, double ph) {
    if (ll > bestLl || (ll == bestLl && ll > kNegInf && pos < bestPos)) {
      bestLl = ll;
      bestPhase = ph;
      bestPos = pos;
    }
  };
  if (splitScan) {
    Impl other = m;  // the second pass's state: what a pass derives and the tables it fills
    std::vector<double> otherU = u_;
    std::vector<double> otherSpeed = speed_;
    const std::thread::id giver = std::this_thread::get_id();
    auto runPass = [&](Impl& mm, std::vector<double>& uu, std::vector<double>& ss, double ph, double below) {
      setPhase(mm, uu, ss, ph);
      const Emission em{&mm, g, &uu, &ss, kStructureEmissionFloor};
      return forward(mm, em, below);
    };
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = 0; k < 32; k += 2) {
        double ph0 = 0.0;
        double ph1 = 0.0;
        const int pos0 = place(pass, k, ph0);
        const int pos1 = place(pass, k + 1, ph1);
        const double below = bestLl;
        double ll0 = kNegInf;
        double ll1 = kNegInf;
        runBeside([&] { ll0 = runPass(m, u_, speed_, ph0, below); },
                  [&] {
                    ll1 = runPass(other, otherU, otherSpeed, ph1, below);
                    if (std::this_thread::get_id() != giver) {
                      gScanHalvesElsewhere.fetch_add(1);
                    }
                  });
        update(ll0, pos0, ph0);
        double again = 0.0;
        if (place(pass, k + 1, again) == pos1 && again != ph1) {
          ph1 = again;  // the first moved the best a fine phase is placed about
          ll1 = runPass(m, u_, speed_, ph1, bestLl);
        }
        update(ll1, pos1, ph1);
      }
    }
  }
  for (int pass = 0; pass < 2 && !splitScan; ++pass) {
    for (int k = 0; k < 32; ++k) {
      double ph = 0.0;
      const int pos = place(pass, k, ph);
      setPhase(m, u_, speed_, ph);
      Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
      const bool sharp = em.sharp();
      if (sharp) {
        phaseKey(m, em, key);
        const auto same = std::find_if(scanned.begin(), scanned.end(), [&](const Scanned& x) { return x.key == key; });
        if (same != scanned.end()) {
          // the same likelihood (-inf: that pass stopped early, it cannot be the best)
          if (same->ll > kNegInf && same->ll == bestLl && pos < bestPos) {
            bestPos = pos;
            bestPhase = ph;
          }
          continue;
        }
      }
      const double ll = forward(m, em, bestLl);
      if (sharp) {
        scanned.push_back({key, ll});
      }
      update(ll, pos, ph);
    }
  }
  m.nBoundaries = allBoundaries;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u_[b] = base[b] + bestPhase;
  }
  {
    const Design d = layout(m);
    if (d.nAffine >= 1 && static_cast<int>(m.theta.size()) == d.nCols) {
      m.theta[0] = bestPhase - m.uShift;  // computeTrajectory() then gives u_ back
      m.startEvaluable = true;
    }
  }
  deriveFromTrajectory(m, obs_, g, u_, speed_);
  Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
  runViterbi(m, em, opt_.slipFloor);
  m.havePath = true;
  m.haveTheta = false;
}

double Engine::scoreTrajectory(double u0, double nuPerSec) {
  Impl& m = *impl_;
  // the forward pass reads an edge filter's counts per boundary, never its list of accepted
  // pulses (a debounce at 360 pulses per sample listed them all in every score; issue 13)
  m.edgeCountsOnly = true;
  const Emission em = layLine(m, terms_, obs_, offsets_, u0, nuPerSec, u_, speed_, keepRunTables(m));
  runTablesLaid(m);
  m.edgeCountsOnly = false;
  // in a scan, a trajectory the forward pass reads the same as one scored before has its score
  // (exact: with sharp boundaries the pass reads only the predicted indices and the counts)
  // (the key is built in a buffer kept by the thread, copied only into the memo: issue 13, a key
  // of 65 entries grown one by one was a fifth of the edge jitter's block fit at 180 pulses a sample)
  thread_local std::vector<std::int64_t> key;
  const bool memo = m.scoreMemo != nullptr && em.sharp();
  if (memo) {
    phaseKey(m, em, key);
    const auto it = m.scoreMemo->find(key);
    if (it != m.scoreMemo->end()) {
      return it->second;
    }
  }
  ForwardOut fo;
  fo.abandonBelow = m.scoreAbandonBelow;
  runForward(m, em, opt_.slipFloor, fo);
  if (memo) {
    m.scoreMemo->emplace(key, fo.logLik);
  }
  return fo.logLik;
}

void Engine::seedTrajectory(double u0, double nuPerSec) {
  Impl& m = *impl_;
  const Emission em = layLine(m, terms_, obs_, offsets_, u0, nuPerSec, u_, speed_);
  runViterbi(m, em, opt_.slipFloor);
  m.havePath = true;
  m.haveTheta = false;
}

/// Candidate counts per sample of a constant-speed wheel from the count sequence's spectrum.
/// The ideal counts floor(u0 + x n) - floor(u0 + x (n-1)) carry a sawtooth at f = frac(x)
/// cycles per sample and its harmonics k f (folded into 0..1/2), all of similar strength when f
/// is small; missed or spurious pulses do not move them, they only bias the mean count. So every
/// strong line is a candidate harmonic of f, and every candidate x = n + f or n + 1 - f within
/// reach of the mean count is returned, for the likelihood to choose.
std::vector<double> spectralCandidates(const std::vector<std::int64_t>& counts, std::size_t n) {
  std::vector<std::size_t> slot(std::min(n, counts.size()));
  for (std::size_t i = 0; i < slot.size(); ++i) {
    slot[i] = i;
  }
  return spectralCandidates(counts, slot, slot.size());
}

std::vector<std::size_t> gridSlots(const std::vector<double>& t, double ts) {
  std::vector<std::size_t> slot(t.size(), 0);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    // a step that is not a gap is one slot, whatever its jitter (the engine's own rule)
    slot[i] = slot[i - 1] + (dt > kGapFactor * ts ? static_cast<std::size_t>(std::round(dt / ts)) : 1U);
  }
  return slot;
}

std::vector<double> spectralCandidates(const std::vector<std::int64_t>& counts, const std::vector<std::size_t>& slot,
                                       std::size_t n) {
  constexpr std::size_t kMaxSlots = 1U << 14;
  n = std::min(n, slot.size());
  while (n > 0 && slot[n - 1] >= kMaxSlots) {
    --n;
  }
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean += static_cast<double>(counts[i]);
  }
  mean /= static_cast<double>(std::max<std::size_t>(n, 1));
  std::vector<double> out{mean};
  if (n < 64) {
    return out;
  }
  const std::size_t slots = slot[n - 1] + 1;
  std::vector<double> x(slots * 4, 0.0);  // an empty slot: the mean (0 after its removal)
  for (std::size_t i = 0; i < n; ++i) {
    x[slot[i]] = static_cast<double>(counts[i]) - mean;
  }
  std::size_t m = 0;
  const std::vector<double> p = numeric::powerSpectrum(x, m);
  std::vector<std::pair<double, std::size_t>> peaks;
  for (std::size_t k = 2; k + 1 < p.size(); ++k) {
    if (p[k] > p[k - 1] && p[k] >= p[k + 1]) {
      peaks.emplace_back(p[k], k);
    }
  }
  std::sort(peaks.rbegin(), peaks.rend());
  const double reach = 0.35 * std::max(mean, 1.0) + 0.05;
  for (std::size_t i = 0; i < peaks.size() && i < 6; ++i) {
    const std::size_t k = peaks[i].second;
    // parabolic refinement of the peak position
    const double a = p[k - 1];
    const double b = p[k];
    const double c = p[k + 1];
    const double den = a - 2.0 * b + c;
    const double fp = (static_cast<double>(k) + (den < 0.0 ? 0.5 * (a - c) / den : 0.0)) / static_cast<double>(m);
    for (int h = 1; h <= 8; ++h) {
      for (int j = 0; j < h; ++j) {
        for (double sign : {1.0, -1.0}) {
          double f = (sign * fp + j) / h;
          f -= std::floor(f);
          for (int base = static_cast<int>(std::floor(mean - reach)) - 1;
               base <= static_cast<int>(std::ceil(mean + reach)); ++base) {
            const double cand = base + f;
            if (cand >= 0.0 && std::fabs(cand - mean) <= reach) {
              out.push_back(cand);
            }
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [](double u, double v) { return std::fabs(u - v) < 1e-4; }), out.end());
  return out;
}

void Engine::progressiveStart() {
  Impl& m = *impl_;
  std::size_t len = kProgressiveBlock;
  // the sub-fits carry the model's terms (a missed-pulse channel matters for the path)
  auto makeSub = [&](std::size_t n) {
    auto e = std::make_unique<Engine>(obs_.slice(0, n), opt_);
    e->setTerms(cloneTerms());
    return e;
  };
  // every speed of `alive` at 16 phases on engine e's block: the best line (phase ph, xBest
  // counts a sample) and its likelihood; `alive` keeps the speeds within kStartAliveNats of it.
  // Only a strictly better score replaces the best: a pass that cannot end above it stops early
  // (-inf), and one the memo knows is not run again (its stored score is then the same, or -inf
  // when it stopped early against a best no higher than today's)
  std::vector<double> alive;
  auto scanSpeeds = [&](Engine& e, double& phBest, double& xBest) {
    double bestLl = kNegInf;
    std::vector<double> candLl(alive.size(), kNegInf);
    std::map<std::vector<std::int64_t>, double> seen;
    e.impl_->scoreMemo = &seen;
    const ScoreRunScope run(*e.impl_);  // only lines scored on e until the scan ends
    for (std::size_t c = 0; c < alive.size(); ++c) {
      for (int i = 0; i < 16; ++i) {
        const double ph = i / 16.0;
        e.impl_->scoreAbandonBelow = bestLl;
        const double ll = e.scoreTrajectory(ph, alive[c] / m.ts);
        candLl[c] = std::max(candLl[c], ll);
        if (ll > bestLl) {
          bestLl = ll;
          phBest = ph;
          xBest = alive[c];
        }
      }
    }
    e.impl_->scoreMemo = nullptr;
    e.impl_->scoreAbandonBelow = kNegInf;
    std::vector<double> kept;
    for (std::size_t c = 0; c < alive.size(); ++c) {
      if (candLl[c] >= bestLl - kStartAliveNats) {
        kept.push_back(alive[c]);
      }
    }
    alive = kept;
    return bestLl;
  };
  auto sub = makeSub(len);
  {
    // two starts for the first block: the raw cumulative count, and the spectral speed with the
    // best of 32 phases; keep the better
    auto alt = makeSub(len);
    // every spectral candidate speed at 16 phases on the first block; the best by likelihood.
    // Fast wheels have thousands of candidates (every harmonic reading at every whole count
    // within reach): they are first ranked at 4 phases on the first 64 samples, and only the
    // best kept for the full scoring. The spectrum runs on the sampling grid across gaps (lost
    // samples leave their slots empty): a gap does not stop the wheel, and the samples before
    // the first gap alone can be too few to tell the speed (a bus that loses a sample every 30).
    std::vector<double> cands = spectralCandidates(m.countsEff, gridSlots(obs_.t, m.ts), m.nSamples);
    constexpr std::size_t kKeep = 48;
    constexpr std::size_t kShort = 64;
    if (cands.size() > kKeep && len > 2 * kShort) {
      auto shortSub = makeSub(kShort);
      std::vector<std::pair<double, double>> ranked;  // (score, candidate)
      ranked.reserve(cands.size());
      std::map<std::vector<std::int64_t>, double> seen;
      shortSub->impl_->scoreMemo = &seen;
      // Only the kKeep best are kept, so a pass stops as soon as it cannot end above the kKeep-th
      // best of the candidates scored before it (ForwardOut::abandonBelow; issue 13: at 360 pulses
      // a sample the ranking scores 80 000 speeds at 4 phases, in every cold start). Exact: a pass
      // stopped early scores -inf where its likelihood was below that bound; a recorded score is
      // never above the likelihood, so the bound is at most the kKeep-th best likelihood scored
      // before, and a candidate whose best line is below it has kKeep strictly better ones and is
      // not kept, whatever the order they were scored in; every kept candidate has its exact score
      // (its best pass was not stopped), so the stable sort below keeps the same ones in the same
      // order. The bound never falls, so a -inf the memo holds is below today's bound too.
      // The candidates are scored nearest the short block's mean count first: without slips a
      // line's cumulative count over the block is the logged one to within its last pulse, so the
      // best lines are among the first scored and the bound is soon where the kept ones are.
      double shortMean = 0.0;
      for (std::size_t i = 0; i < kShort && i < m.countsEff.size(); ++i) {
        shortMean += static_cast<double>(m.countsEff[i]);
      }
      shortMean /= static_cast<double>(std::max<std::size_t>(1, std::min(kShort, m.countsEff.size())));
      std::vector<std::size_t> order(cands.size());
      for (std::size_t i = 0; i < order.size(); ++i) {
        order[i] = i;
      }
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return std::fabs(cands[a] - shortMean) < std::fabs(cands[b] - shortMean);
      });
      std::vector<double> score(cands.size(), kNegInf);
      std::priority_queue<double, std::vector<double>, std::greater<double>> keptScores;
      // A score is first bounded from its first kRankPrefixSamples samples (rankLinePrefixBound():
      // their log-likelihood, exact, plus the most each later sample can add), and a line whose
      // bound is below the kKeep-th best so far scores -inf without the pass on the whole block
      // (issue 13: the whole block's line, its emission and the forward pass's own bounds cost 64
      // boundaries for a pass that stops after a few). Exact for the same reason as the early stop:
      // the bound is at least the line's likelihood, so a line ruled out has kKeep strictly better
      // ones before it and is not kept; a kept line is never ruled out and keeps its exact score.
      // Not where the memo serves the scores (a sharp emission): there a line read the same as one
      // scored before costs a lookup, the pass's own early stop cuts the rest, and the prefix passes,
      // which the memo does not see, only add to it (the sharp candidates' block fits took twice as
      // long with them: test InitialFits.TheRankingLeavesASharpModelsScoresToTheMemo).
      Impl& sm = *shortSub->impl_;
      const ScoreRunScope run(sm);  // only lines laid on the short block until the ranking ends
      const bool sharpLine = layLine(sm, shortSub->terms_, shortSub->obs_, shortSub->offsets_, 0.125,
                                     cands[order.front()] / m.ts, shortSub->u_, shortSub->speed_)
                                 .sharp();
      runTablesLaid(sm);
      const bool memoServes = sm.scoreMemo != nullptr && sharpLine;
      std::vector<std::size_t> prefixes;  // the prefixes' boundaries, shortest first
      for (const std::size_t want : kRankPrefixSamples) {
        const std::size_t pb = !memoServes && rankPrefixUsable(sm) ? rankPrefixBoundaries(sm, want) : 0;
        if (pb > 0) {
          prefixes.push_back(pb);
        }
      }
      const std::vector<double> restAfter =
          prefixes.empty() ? std::vector<double>{} : restAfterSamples(sm, shortSub->opt_.slipFloor);
      for (const std::size_t k : order) {
        double best = kNegInf;
        const double bound = keptScores.size() < kKeep ? kNegInf : keptScores.top();
        const bool earlyStop = gRankEarlyStop.load();
        shortSub->impl_->scoreAbandonBelow = earlyStop ? bound : kNegInf;
        for (int i = 0; i < 4; ++i) {
          const double ph = i / 4.0 + 0.125;
          gRankScores.fetch_add(1);
          bool ruledOut = false;
          for (std::size_t p = 0; p < prefixes.size() && earlyStop && bound > kNegInf && !ruledOut; ++p) {
            const double most = rankLinePrefixBound(
                sm, shortSub->terms_, shortSub->obs_, shortSub->offsets_, ph, cands[k] / m.ts, shortSub->u_,
                shortSub->speed_, shortSub->opt_.slipFloor, prefixes[p], restAfter, keepRunTables(sm));
            ruledOut = rankPrefixRulesOut(most, bound);
          }
          if (ruledOut) {
            gRankScoresStopped.fetch_add(1);
            continue;  // its likelihood is below the bound: -inf, as a stopped pass
          }
          gRankFullScores.fetch_add(1);
          const double ll = shortSub->scoreTrajectory(ph, cands[k] / m.ts);
          if (ll == kNegInf && shortSub->impl_->scoreAbandonBelow > kNegInf) {
            gRankScoresStopped.fetch_add(1);
          }
          best = std::max(best, ll);
        }
        score[k] = best;
        if (keptScores.size() < kKeep) {
          keptScores.push(best);
        } else if (best > keptScores.top()) {
          keptScores.pop();
          keptScores.push(best);
        }
      }
      for (std::size_t k = 0; k < cands.size(); ++k) {
        ranked.emplace_back(score[k], cands[k]);
      }
      shortSub->impl_->scoreAbandonBelow = kNegInf;
      shortSub->impl_->scoreMemo = nullptr;
      std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::vector<double> kept;
      for (std::size_t i = 0; i < ranked.size() && kept.size() < kKeep; ++i) {
        kept.push_back(ranked[i].second);
      }
      cands = kept;
    }
    alive = cands;
    double bestPhase = 0.0;
    double x = cands.front();
    scanSpeeds(*alt, bestPhase, x);
    alt->seedTrajectory(bestPhase, x / m.ts);
    const double llAlt = alt->refitStructure();
    const double llRaw = sub->refitStructure();
    if (llAlt > llRaw) {
      sub = std::move(alt);
    }
  }
  while (len < m.nSamples) {
    const auto& su = sub->u_;
    const Impl& sm = *sub->impl_;
    double nu = (su.back() - su.front()) / (sm.tB.back() - sm.tB.front());
    double u0 = su.front();
    len = std::min(m.nSamples, len * 4);
    // A short block fits a near-alias speed (one whose boundaries drift against the pulses by
    // less than a spacing over the block) as well as the true one, and its refit can end anywhere
    // among them; so the speeds the previous block could not tell apart are scanned again on the
    // longer one, and their best line replaces the refit's line if it is strictly better there.
    if (len >= m.nSamples) {
      if (alive.size() > 1) {
        const double llLine = scoreTrajectory(u0, nu);
        double ph = 0.0;
        double xs = 0.0;
        if (scanSpeeds(*this, ph, xs) > llLine) {
          u0 = ph;
          nu = xs / m.ts;
        }
      }
      seedTrajectory(u0, nu);
      return;
    }
    auto next = makeSub(len);
    next->seedTrajectory(u0, nu);
    const double llNext = next->refitStructure();
    if (alive.size() > 1) {
      auto scan = makeSub(len);
      double ph = 0.0;
      double xs = 0.0;
      scanSpeeds(*scan, ph, xs);
      scan->seedTrajectory(ph, xs / m.ts);
      if (scan->refitStructure() > llNext) {
        next = std::move(scan);
      }
    }
    sub = std::move(next);
  }
  seedTrajectory(sub->u_.front(),
                 (sub->u_.back() - sub->u_.front()) / (sub->impl_->tB.back() - sub->impl_->tB.front()));
}

}  // namespace rwtacho::analysis
