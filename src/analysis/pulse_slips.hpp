// The engine's slip tables for channels that depend on which pulses pass in a sample (SlipScope
// Pulse or Sample, include/rwtacho/effects/model_term.hpp): the transition probabilities of one
// sample differ by the previous state A_(n-1) (the pulses A_(n-1)+1.. pass), so the forward and
// Viterbi steps weigh each previous state with its own table. Channels of scope Count take the
// engine's count-only tables (slip_tables.cpp); a model with any other channel takes these, which
// convolve every channel and apply the same floor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::analysis {

/// The sample a step is for, as the engine knows it.
struct SlipStepSample {
  std::size_t sample = 0;
  double tSec = 0.0;
  const std::int64_t* counts = nullptr;  ///< the log's counts (after the counter model), samples 0..n-1 visible
};

class PulseSlips {
 public:
  /// For these channels and slip tables of delta = -halfWidth..halfWidth; the floor spreads an
  /// unexplained slip over 1..floorSlips pulses either way (engine_impl.hpp's kBaseHalfWidth).
  /// active() is false when every channel has scope Count (the engine's own tables then serve).
  void prepare(const std::vector<const effects::SlipChannel*>& slips, int halfWidth, int floorSlips, int pulsesPerRev,
               double tsSec);
  bool active() const { return active_; }
  /// The states the forward steps computed since resetWork(): emissions and reached states.
  std::size_t work() const { return work_; }
  /// The rows pmfRow() was asked for since resetWork() (the noise floor's predictive sum reads them).
  std::size_t pmfLookups() const { return lookups_; }
  /// The rows the tables filled since resetWork() (pmf and transition rows) and the slip
  /// probabilities they keep for them.
  std::size_t rowsFilled() const { return rowsFilled_; }
  std::size_t valuesKept() const { return valuesKept_; }
  /// The forward pass's loops over a step's reached states after its sums (the normalisation, the
  /// next step's argmax and active states), since resetWork(); countScan() counts one.
  std::size_t scans() const { return scans_; }
  void countScan() { ++scans_; }
  /// The pmf rows the tables computed since resetWork(), and the loops over a dense row of
  /// 2H + 1 slips they ran for them (to clear it, floor it, list its slips).
  std::size_t pmfRowsComputed() const { return pmfRowsComputed_; }
  std::size_t densePasses() const { return densePasses_; }
  /// The values of those dense rows the tables floored and tested against kNegligibleSlip.
  std::size_t denseValues() const { return denseValues_; }
  /// The slips of shared rows the steps ran since resetWork() (sharedTaps()), and the binary
  /// searches they ran for the active states each slip takes into the window.
  std::size_t sharedSlips() const { return sharedSlips_; }
  std::size_t tapSearches() const { return tapSearches_; }
  /// The tests fillRow() ran on the dense row's slips outside the floor's for where the channels
  /// wrote, since resetWork(): one per slip, or one per four slips that are all 0.
  std::size_t zeroTests() const { return zeroTests_; }
  /// The pmfs of channels of scope Count the tables computed since resetWork() (countPmf()).
  std::size_t countPmfsComputed() const { return countPmfsComputed_; }
  void resetWork() {
    work_ = 0;
    lookups_ = 0;
    scans_ = 0;
    rowsFilled_ = 0;
    valuesKept_ = 0;
    pmfRowsComputed_ = 0;
    densePasses_ = 0;
    denseValues_ = 0;
    tapSearches_ = 0;
    sharedSlips_ = 0;
    countPmfsComputed_ = 0;
    zeroTests_ = 0;
  }
  /// The class of sample s's rows when every state reads the same pmf row for a true count (no
  /// channel of scope Pulse, a cacheable history class): pmfRow(s, any firstPulse, m) is then the
  /// same row for every sample of this class; -1 otherwise.
  int sharedRowClass(const SlipStepSample& s) const { return rowsShared(s) ? classOf(s) : -1; }

  /// The steps read a row only where it exceeds this: a count-only channel convolved in (a
  /// binomial, a Poisson) leaves every slip some mass, if 1e-100, which would make each row dense.
  /// Each step then drops at most (2H + 1) kNegligibleSlip from a sample's sum (the previous
  /// states sum to 1, the emission is at most 1): a relative error of (2H + 1) kNegligibleSlip / S_n
  /// in the sample's probability S_n (docs/analysis.md "The model"; test
  /// PulseForward.LatchWithMissedPulsesIsWithinTheTruncationBound).
  static constexpr double kNegligibleSlip = 1e-30;
  /// A row of slip probabilities P(delta), delta = -H..H, by the slips where it is not
  /// negligible: the steps and the noise floor read no other (a latch row: no slip, the floor's
  /// six, the freeze's count, the catch-up's three, against 2H + 1 slips).
  struct Row {
    std::vector<int> nz;    ///< the indices delta + H with P(delta) > kNegligibleSlip, increasing
    std::vector<double> v;  ///< P(delta) at nz[t]
    std::uint64_t gen = 0;  ///< the tables' generation the row was filled in (0: never)
  };

  /// pmf[delta + H], delta = -H..H, floored, for `truePulses` pulses from `firstPulse` on, every
  /// slip (the negligible ones too: the tests' dense reference). Valid until the next call.
  const double* pmf(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor);
  /// The same pmf, its slips above kNegligibleSlip listed.
  const Row& pmfRow(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor);

  /// States first..last of a step's window (first > last: none).
  struct Range {
    int first = 0;
    int last = -1;
  };

  /// The largest sum of a transition row that a step of sample s with logged count c may read
  /// (its class's row, of every pulse mod P when a channel reads the pulse): forwardSums() adds
  /// prev[j] times a row's slips, so with previous states that sum to 1 the step's sum before the
  /// emission is at most this. +inf when the sample's rows are not cached (a class not cacheable).
  double transitionSumBound(const SlipStepSample& s, std::int64_t c, double slipFloor);

  /// One forward step's sums: cur[i] += prev[j] * P(delta = shift + i - j | c + delta pulses from
  /// pulse prevLo + j + 1 on) over the active previous states j (in their order) and the states i
  /// in [0, win) their rows' non-zero slips reach; cur must be 0 there before. Returns the range
  /// of the states reached: cur is 0 outside it, so the emission is needed only there.
  Range forwardSums(const SlipStepSample& s, const double* prev, const int* active, int nActive, std::int64_t prevLo,
                    std::int64_t shift, std::int64_t c, int win, double* cur, double slipFloor);

  /// One Viterbi step's maxima: the same with the maximum instead of the sum (cur 0 before);
  /// back[i] gets the best j where a state reaches i (the first of equal candidates) and is left
  /// as it is elsewhere.
  Range viterbiMaxima(const SlipStepSample& s, const double* prev, const int* active, int nActive, std::int64_t prevLo,
                      std::int64_t shift, std::int64_t c, int win, double* cur, std::uint16_t* back, double slipFloor);

 private:
  /// The transition row of logged count c: p[delta + H] = P(delta | c + delta pulses from
  /// firstPulse on), 0 where c + delta < 0; uncached rows go to buffer `slot` (one per active
  /// state of a step).
  const Row& transitions(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t c, double slipFloor, int slot);
  /// The steps' common part: rows_[q] = the row of active state q.
  void rowsFor(const SlipStepSample& s, const int* active, int nActive, std::int64_t prevLo, std::int64_t c,
               double slipFloor);
  /// The floor of the count-only tables (slip_tables.cpp, slipPmf), which compute() and fillRow()
  /// both apply, so that a row's values are the dense reference's to the last bit: an unexplained
  /// slip i of up to floorSlips pulses either way (isFloorSlip()) gets slipFloor, and every slip
  /// keeps floorKeep() of the channels' value x.
  bool isFloorSlip(int i) const { return i != 0 && std::abs(i) <= floorSlips_; }
  double floorKeep(double slipFloor) const { return 1.0 - slipFloor * 2.0 * floorSlips_; }
  static double floored(double keep, double x, bool floorSlip, double slipFloor) {
    return keep * x + (floorSlip ? slipFloor : 0.0);
  }
  /// The dense pmf, floored: every slip (pmf(), the tests' dense reference).
  void compute(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor,
               double* out);
  /// A channel of scope Count's pmf for its true pulses (slip_tables.cpp's count-only channels,
  /// convolved into these rows: missed or spurious pulses beside a latch): it depends on the true
  /// pulses alone, yet every row of those pulses (each history class, each logged count's
  /// transition rows) computed it again (a binomial's lgamma per slip). Computed once per
  /// generation of the tables and true count (once per generation for a channel that does not
  /// depend on the count, SlipChannel::dependsOnCount()), its slips that are not 0 listed.
  struct CountPmf {
    std::vector<int> nz;    ///< delta + H where the channel's P(delta) is not 0, increasing
    std::vector<double> v;  ///< P(delta) at nz[t]
    std::uint64_t gen = 0;
  };
  const CountPmf& countPmf(std::size_t channel, const effects::SlipSample& ss);
  /// The channels' pmf written into out, which must be 0 before (compute() less its floor).
  void channels(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double* out);
  /// compute()'s row as its slips above kNegligibleSlip, in one loop over the dense row (the
  /// floor, the listing, and the clearing of rowBuf_ for the next row).
  void fillRow(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor, Row& r);
  /// fillRow()'s listing: slip i of floored value p (its index and value when above
  /// kNegligibleSlip); rowBuf_'s slips first..last outside the floor's, where the channels wrote
  /// (listOne(): one slip, cleared after), their zeros passed over four at a time.
  void list(int i, double p, Row& r);
  void listWritten(int first, int last, double keep, Row& r);
  void listOne(int i, double keep, Row& r);
  /// The sample's class for the caches: 0 when every channel has scope Count or Pulse, the Sample
  /// channels' historyClass combined, or -1 when one of them is not cacheable.
  int classOf(const SlipStepSample& s) const;
  int sampleClass(const SlipStepSample& s) const;
  const Row& pmfOf(const SlipStepSample& s, int cls, std::int64_t firstPulse, std::int64_t truePulses,
                   double slipFloor);
  std::uint64_t key(std::int64_t a, std::int64_t firstPulse, int cls) const;
  /// firstPulse mod P when a channel of scope Pulse reads it, else 0 (one table for every pulse).
  std::int64_t pulseKey(std::int64_t firstPulse) const;
  /// The cached row for (a, firstPulse mod P, cls): a direct index for small a and cls (the
  /// forward pass's inner loops read these), the map beyond; stale (gen != gen_) until filled.
  /// The direct rows outlive a change of the tables (prepare(), a new floor): they are refilled
  /// in their buffers, not allocated again.
  Row& cached(std::unordered_map<std::uint64_t, Row>& map, std::vector<Row>& direct, std::int64_t a,
              std::int64_t firstPulse, int cls);
  void newGeneration();
  void checkFloor(double slipFloor);

  std::vector<const effects::SlipChannel*> slips_;
  bool active_ = false;
  bool byPulse_ = false;    ///< a channel of scope Pulse: tables differ by firstPulse mod P
  bool cacheable_ = false;  ///< every channel of scope Count or Pulse: tables depend on (count, pulse mod P)
                            ///< (and on the sample's class, classOf, with channels of scope Sample)
  int h_ = 0;
  int floorSlips_ = 0;
  int p_ = 1;
  double ts_ = 0.0;
  double floor_ = -1.0;    ///< the floor the caches hold
  std::uint64_t gen_ = 1;  ///< the tables' generation: rows of another are stale
  std::unordered_map<std::uint64_t, Row> pmfCache_;
  std::unordered_map<std::uint64_t, Row> transCache_;
  std::vector<Row> pmfDirect_, transDirect_;
  std::unordered_map<std::uint64_t, std::vector<double>> denseCache_;  ///< pmf()'s rows (the tests')
  mutable std::size_t classSample_ = 0;                                ///< classOf's last sample and log, and its class
  mutable const std::int64_t* classCounts_ = nullptr;
  mutable int class_ = -2;
  Row pmfOut_;
  std::vector<double> dense_;   ///< pmf()'s row when it is not cached
  std::vector<double> rowBuf_;  ///< fillRow()'s dense row: all 0 between rows
  std::vector<double> one_, conv_;
  std::vector<Row> transOut_;  ///< per active state, when nothing is cached
  /// a step's rows by their buffers (which stay put when the caches grow; the Rows may move)
  struct RowView {
    const double* v;
    const int* nz;
    std::size_t n;
  };
  std::vector<RowView> rows_;
  /// every active state of the sample reads the same row (no channel of scope Pulse, a cacheable
  /// class): the steps then run slip by slip (forwardSums())
  bool rowsShared(const SlipStepSample& s) const;
  /// a slip's run of active states qLo..qHi-1 that reach the window, state i = active[q] + base
  struct Tap {
    std::int64_t base = 0;
    int qLo = 0;
    int qHi = 0;
  };
  std::vector<Tap> taps_;
  /// taps_ for one row over the active states, the range of the states they reach (and the work)
  Range sharedTaps(const int* active, int nActive, std::int64_t shift, int win, const RowView& row);
  std::size_t work_ = 0;
  std::size_t lookups_ = 0;
  std::size_t rowsFilled_ = 0;
  std::size_t valuesKept_ = 0;
  std::size_t scans_ = 0;
  std::size_t pmfRowsComputed_ = 0;
  std::size_t densePasses_ = 0;
  std::size_t denseValues_ = 0;
  std::size_t tapSearches_ = 0;
  std::size_t sharedSlips_ = 0;
  std::size_t countPmfsComputed_ = 0;
  std::size_t zeroTests_ = 0;
  std::vector<std::vector<CountPmf>> countPmfs_;  ///< by channel (of scope Count), then true pulses
  std::vector<char> countFree_;  ///< by channel: 1 when its pmf does not depend on the count (one kept, at 0)
  CountPmf countOut_;            ///< countPmf() beyond kMaxCountPmfs true pulses
};

}  // namespace rwtacho::analysis
