// Slip tables by pulse (see pulse_slips.hpp).
#include "pulse_slips.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace rwtacho::analysis {

namespace {

constexpr int kClassShift = 44;
constexpr int kMaxCombinedClass = 1 << 18;
constexpr int kDirectClasses = 4;  // PulseSlips::cached(): classes and rows (count + H)
constexpr std::int64_t kDirectRows =
    1 << 12;  // with a direct index  // classes of several Sample channels: beyond, not cached
constexpr int kMaxHistoryClassL = effects::SlipChannel::kMaxHistoryClass;
constexpr std::size_t kMaxCountPmfs = 1 << 16;  // countPmf() keeps the pmfs of fewer true pulses

std::int64_t floorMod(std::int64_t a, int p) {
  const std::int64_t r = a % p;
  return r < 0 ? r + p : r;
}

}  // namespace

void PulseSlips::prepare(const std::vector<const effects::SlipChannel*>& slips, int halfWidth, int floorSlips,
                         int pulsesPerRev, double tsSec) {
  slips_ = slips;
  active_ = false;
  cacheable_ = true;
  byPulse_ = false;
  for (const auto* ch : slips_) {
    const effects::SlipScope sc = ch->scope();
    active_ = active_ || sc != effects::SlipScope::Count;
    cacheable_ = cacheable_ && sc != effects::SlipScope::Sample;
    byPulse_ = byPulse_ || sc == effects::SlipScope::Pulse;
  }
  h_ = halfWidth;
  floorSlips_ = floorSlips;
  p_ = std::max(pulsesPerRev, 1);
  ts_ = tsSec;
  floor_ = -1.0;
  newGeneration();
  class_ = -2;
  const auto width = static_cast<std::size_t>(2 * h_ + 1);
  dense_.assign(width, 0.0);
  rowBuf_.assign(width, 0.0);
  one_.assign(width, 0.0);
  conv_.assign(width, 0.0);
  countPmfs_.resize(slips_.size());  // the kept pmfs are stale (newGeneration()), their buffers kept
  countFree_.assign(slips_.size(), 0);
  for (std::size_t k = 0; k < slips_.size(); ++k) {
    countFree_[k] = slips_[k]->scope() == effects::SlipScope::Count && !slips_[k]->dependsOnCount() ? 1 : 0;
  }
}

void PulseSlips::newGeneration() {
  // every row is stale; the direct rows keep their buffers for the next fill
  ++gen_;
  pmfCache_.clear();
  transCache_.clear();
  denseCache_.clear();
}

void PulseSlips::checkFloor(double slipFloor) {
  if (slipFloor != floor_) {
    newGeneration();
    floor_ = slipFloor;
  }
}

std::int64_t PulseSlips::pulseKey(std::int64_t firstPulse) const { return byPulse_ ? floorMod(firstPulse, p_) : 0; }

std::uint64_t PulseSlips::key(std::int64_t a, std::int64_t firstPulse, int cls) const {
  // a >= -H (a count or a number of pulses, shifted to be non-negative) and the pulse mod P in the
  // low bits (below 2^44 for any count a log holds), the sample's class above them
  return (static_cast<std::uint64_t>(cls) << kClassShift) |
         (static_cast<std::uint64_t>(a + h_) * static_cast<std::uint64_t>(p_) +
          static_cast<std::uint64_t>(pulseKey(firstPulse)));
}

PulseSlips::Row& PulseSlips::cached(std::unordered_map<std::uint64_t, Row>& map, std::vector<Row>& direct,
                                    std::int64_t a, std::int64_t firstPulse, int cls) {
  const std::int64_t row = a + h_;
  if (cls < kDirectClasses && row < kDirectRows) {
    const auto pulses = static_cast<std::size_t>(byPulse_ ? p_ : 1);  // pulseKey()'s values
    const auto i =
        (static_cast<std::size_t>(row) * pulses + static_cast<std::size_t>(pulseKey(firstPulse))) * kDirectClasses +
        static_cast<std::size_t>(cls);
    if (i >= direct.size()) {
      direct.resize(i + 1);
    }
    return direct[i];
  }
  return map[key(a, firstPulse, cls)];
}

int PulseSlips::classOf(const SlipStepSample& s) const {
  if (cacheable_) {
    return 0;
  }
  // the forward pass asks for every state and slip of a sample: the class is the sample's
  if (class_ != -2 && classSample_ == s.sample && classCounts_ == s.counts) {
    return class_;
  }
  classSample_ = s.sample;
  classCounts_ = s.counts;
  class_ = sampleClass(s);
  return class_;
}

int PulseSlips::sampleClass(const SlipStepSample& s) const {
  effects::SlipSample ss;
  ss.sample = s.sample;
  ss.tSec = s.tSec;
  ss.pulsesPerRev = p_;
  ss.tsSec = ts_;
  ss.counts = s.counts;
  int cls = 0;
  for (const auto* ch : slips_) {
    if (ch->scope() != effects::SlipScope::Sample) {
      continue;
    }
    const int k = ch->historyClass(ss);
    if (k < 0 || k >= effects::SlipChannel::kMaxHistoryClass || cls > kMaxCombinedClass / kMaxHistoryClassL) {
      return -1;
    }
    cls = cls * effects::SlipChannel::kMaxHistoryClass + k;
  }
  return cls;
}

void PulseSlips::compute(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor,
                         double* out) {
  const int h = h_;
  const auto width = static_cast<std::size_t>(2 * h + 1);
  std::fill(out, out + width, 0.0);
  ++densePasses_;
  channels(s, firstPulse, truePulses, out);
  const double keep = floorKeep(slipFloor);
  ++densePasses_;
  for (int i = -h; i <= h; ++i) {
    double& p = out[i + h];
    p = floored(keep, p, isFloorSlip(i), slipFloor);
  }
}

const PulseSlips::CountPmf& PulseSlips::countPmf(std::size_t channel, const effects::SlipSample& ss) {
  // a channel whose pmf does not depend on the true count keeps one, at 0 (countFree_)
  const auto m =
      countFree_[channel] != 0 ? std::size_t{0} : static_cast<std::size_t>(std::max<std::int64_t>(ss.truePulses, 0));
  std::vector<CountPmf>& byPulses = countPmfs_[channel];
  CountPmf* q = &countOut_;
  if (m < kMaxCountPmfs) {
    if (m >= byPulses.size()) {
      byPulses.resize(m + 1);
    }
    q = &byPulses[m];
    if (q->gen == gen_) {
      return *q;
    }
  }
  ++countPmfsComputed_;
  std::fill(one_.begin(), one_.end(), 0.0);
  slips_[channel]->deltaPmfAt(ss, h_, one_.data());
  q->nz.clear();
  q->v.clear();
  for (int i = 0; i < 2 * h_ + 1; ++i) {
    const double x = one_[static_cast<std::size_t>(i)];
    if (x != 0.0) {
      q->nz.push_back(i);
      q->v.push_back(x);
    }
  }
  q->gen = q == &countOut_ ? 0 : gen_;
  return *q;
}

void PulseSlips::channels(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double* out) {
  const int h = h_;
  effects::SlipSample ss;
  ss.sample = s.sample;
  ss.tSec = s.tSec;
  ss.firstPulse = firstPulse;
  ss.truePulses = truePulses;
  ss.pulsesPerRev = p_;
  ss.tsSec = ts_;
  ss.counts = s.counts;
  bool first = true;
  for (std::size_t k = 0; k < slips_.size(); ++k) {
    const auto* ch = slips_[k];
    if (ch->scope() == effects::SlipScope::Count) {
      // its pmf of these true pulses, kept (countPmf()); convolved over its slips that are not 0:
      // the terms left out are a * 0 = 0, which add nothing, so each entry sums the same terms in
      // the same order (i increasing) as the dense loop below
      const CountPmf& q = countPmf(k, ss);
      if (first) {
        for (std::size_t t = 0; t < q.nz.size(); ++t) {
          out[q.nz[t]] = q.v[t];  // out is 0 before: what the channel writes into it
        }
        first = false;
        continue;
      }
      std::fill(conv_.begin(), conv_.end(), 0.0);
      for (int i = -h; i <= h; ++i) {
        const double a = out[i + h];
        if (a == 0.0) {
          continue;
        }
        // slip j = nz - h with -h <= i + j <= h
        const auto from = std::lower_bound(q.nz.begin(), q.nz.end(), std::max(0, -i));
        const int to = std::min(2 * h, 2 * h - i);
        for (auto it = from; it != q.nz.end() && *it <= to; ++it) {
          conv_[static_cast<std::size_t>(i + *it)] += a * q.v[static_cast<std::size_t>(it - q.nz.begin())];
        }
      }
      std::copy(conv_.begin(), conv_.end(), out);
      continue;
    }
    if (first) {
      // the first channel convolved with no slip (1 at delta 0) is its own pmf: 0 + 1 * x = x
      // for every entry, so it writes into the row directly
      ch->deltaPmfAt(ss, h, out);
      first = false;
      continue;
    }
    std::fill(one_.begin(), one_.end(), 0.0);
    ch->deltaPmfAt(ss, h, one_.data());
    std::fill(conv_.begin(), conv_.end(), 0.0);
    for (int i = -h; i <= h; ++i) {
      const double a = out[i + h];
      if (a == 0.0) {
        continue;
      }
      for (int j = std::max(-h, -h - i); j <= std::min(h, h - i); ++j) {
        conv_[static_cast<std::size_t>(i + j + h)] += a * one_[static_cast<std::size_t>(j + h)];
      }
    }
    std::copy(conv_.begin(), conv_.end(), out);
  }
  if (first) {
    out[h] = 1.0;  // no channel: no slip
  }
}

void PulseSlips::list(int i, double p, Row& r) {
  ++denseValues_;
  if (p > kNegligibleSlip) {
    r.nz.push_back(i + h_);
    r.v.push_back(p);
  }
}

void PulseSlips::listWritten(int first, int last, double keep, Row& r) {
  // rowBuf_'s slips first..last, none of the floor's: most are 0 (a latch row has a few slips
  // with weight in 2H + 1), so four at a time are tested for a bit set (+0 is all zero bits; a
  // group with one set, a -0 too, is tested slip by slip as before: the same slips listed)
  double* const row = rowBuf_.data() + h_;
  int i = first;
  for (; i + 3 <= last; i += 4) {
    std::uint64_t w[4];
    std::memcpy(w, row + i, sizeof w);
    ++zeroTests_;
    if ((w[0] | w[1] | w[2] | w[3]) == 0) {
      continue;
    }
    for (int k = i; k < i + 4; ++k) {
      listOne(k, keep, r);
    }
  }
  for (; i <= last; ++i) {
    ++zeroTests_;
    listOne(i, keep, r);
  }
}

void PulseSlips::listOne(int i, double keep, Row& r) {
  double& x = rowBuf_[static_cast<std::size_t>(i + h_)];
  if (x == 0.0) {
    return;
  }
  list(i, floored(keep, x, false, 0.0), r);
  x = 0.0;
}

void PulseSlips::fillRow(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor,
                         Row& r) {
  const int h = h_;
  channels(s, firstPulse, truePulses, rowBuf_.data());  // rowBuf_ is all 0 before (below)
  // compute()'s floor (floored(), so the same values) and the listing of the slips above
  // kNegligibleSlip in one loop, which also clears rowBuf_ for the next row
  const double keep = floorKeep(slipFloor);
  r.nz.clear();
  r.v.clear();
  ++densePasses_;
  // outside the floor's slips a 0 stays 0 (keep * 0 + 0), below kNegligibleSlip: only the
  // channels' non-zero entries and the floor's are floored and listed, in the order of the slips:
  // those below the floor's, the floor's (and no slip), those above
  const int fs = std::min(floorSlips_, h);
  listWritten(-h, -fs - 1, keep, r);
  for (int i = -fs; i <= fs; ++i) {
    double& x = rowBuf_[static_cast<std::size_t>(i + h)];
    const bool floorSlip = isFloorSlip(i);
    if (x == 0.0 && !floorSlip) {
      continue;
    }
    list(i, floored(keep, x, floorSlip, slipFloor), r);
    x = 0.0;
  }
  listWritten(fs + 1, h, keep, r);
  r.gen = gen_;
  ++rowsFilled_;
  valuesKept_ += r.v.size();
}

const double* PulseSlips::pmf(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses,
                              double slipFloor) {
  checkFloor(slipFloor);
  const std::int64_t m = std::max<std::int64_t>(truePulses, 0);
  const auto width = static_cast<std::size_t>(2 * h_ + 1);
  const int cls = classOf(s);
  if (cls < 0) {
    compute(s, firstPulse, m, slipFloor, dense_.data());
    return dense_.data();
  }
  std::vector<double>& row = denseCache_[key(m, firstPulse, cls)];
  if (row.empty()) {
    row.resize(width);
    compute(s, firstPulse, m, slipFloor, row.data());
  }
  return row.data();
}

const PulseSlips::Row& PulseSlips::pmfRow(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses,
                                          double slipFloor) {
  ++lookups_;
  return pmfOf(s, classOf(s), firstPulse, truePulses, slipFloor);
}

const PulseSlips::Row& PulseSlips::pmfOf(const SlipStepSample& s, int cls, std::int64_t firstPulse,
                                         std::int64_t truePulses, double slipFloor) {
  checkFloor(slipFloor);
  const std::int64_t m = std::max<std::int64_t>(truePulses, 0);
  if (cls < 0) {
    ++pmfRowsComputed_;
    fillRow(s, firstPulse, m, slipFloor, pmfOut_);
    return pmfOut_;
  }
  Row& row = cached(pmfCache_, pmfDirect_, m, firstPulse, cls);
  if (row.gen != gen_) {
    ++pmfRowsComputed_;
    fillRow(s, firstPulse, m, slipFloor, row);
  }
  return row;
}

const PulseSlips::Row& PulseSlips::transitions(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t c,
                                               double slipFloor, int slot) {
  checkFloor(slipFloor);
  Row* out = nullptr;
  const int cls = classOf(s);
  if (cls >= 0) {
    out = &cached(transCache_, transDirect_, c, firstPulse, cls);
    if (out->gen == gen_) {
      return *out;
    }
  } else {
    if (transOut_.size() <= static_cast<std::size_t>(slot)) {
      transOut_.resize(static_cast<std::size_t>(slot) + 1);
    }
    out = &transOut_[static_cast<std::size_t>(slot)];
  }
  // the row's non-zero slips: a table of a few slips (a latch that freezes: no slip, or the
  // sample's whole count) is read only where it has mass. Slip d comes from the row of c + d
  // true pulses, where it is kept if above kNegligibleSlip (the entries the steps read)
  out->nz.clear();
  out->v.clear();
  for (int d = -h_; d <= h_; ++d) {
    const std::int64_t mTrue = c + d;
    if (mTrue < 0) {
      continue;
    }
    const Row& row = pmfOf(s, cls, firstPulse, mTrue, slipFloor);
    const auto at = std::lower_bound(row.nz.begin(), row.nz.end(), d + h_);
    if (at != row.nz.end() && *at == d + h_) {
      out->nz.push_back(d + h_);
      out->v.push_back(row.v[static_cast<std::size_t>(at - row.nz.begin())]);
    }
  }
  out->gen = gen_;
  ++rowsFilled_;
  valuesKept_ += out->v.size();
  return *out;
}

double PulseSlips::transitionSumBound(const SlipStepSample& s, std::int64_t c, double slipFloor) {
  if (classOf(s) < 0) {
    return std::numeric_limits<double>::infinity();
  }
  double most = 0.0;
  const int pulses = byPulse_ ? p_ : 1;  // pulseKey()'s values
  for (int k = 0; k < pulses; ++k) {
    const Row& row = transitions(s, k, c, slipFloor, 0);  // cached: the row the steps read
    double sum = 0.0;
    for (const double v : row.v) {
      sum += v;
    }
    most = std::max(most, sum);
  }
  return most;
}

void PulseSlips::rowsFor(const SlipStepSample& s, const int* active, int nActive, std::int64_t prevLo, std::int64_t c,
                         double slipFloor) {
  rows_.resize(static_cast<std::size_t>(nActive));
  for (int q = 0; q < nActive; ++q) {
    const Row& row = transitions(s, prevLo + active[q] + 1, c, slipFloor, q);
    rows_[static_cast<std::size_t>(q)] = RowView{row.v.data(), row.nz.data(), row.nz.size()};
  }
}

bool PulseSlips::rowsShared(const SlipStepSample& s) const { return !byPulse_ && classOf(s) >= 0; }

PulseSlips::Range PulseSlips::sharedTaps(const int* active, int nActive, std::int64_t shift, int win,
                                         const RowView& row) {
  // the active states are increasing, so those a tap k takes into [0, win) are a run of them:
  // i = active[q] + k - shift - H
  taps_.resize(row.n);
  sharedSlips_ += row.n;
  Range r{win, -1};
  for (std::size_t t = 0; t < row.n; ++t) {
    const std::int64_t base = static_cast<std::int64_t>(row.nz[t]) - shift - h_;
    // the first active state at or past -base, and the first at or past win - base: the ends
    // when the slip keeps the first (last) active state inside the window, else searched
    const int* lo = active;
    if (active[0] < -base) {
      ++tapSearches_;
      lo = std::lower_bound(active, active + nActive, -base, [](int a, std::int64_t v) { return a < v; });
    }
    const int* hi = active + nActive;
    if (lo < hi && active[nActive - 1] >= win - base) {
      ++tapSearches_;
      hi = std::lower_bound(lo, active + nActive, win - base, [](int a, std::int64_t v) { return a < v; });
    }
    Tap& tp = taps_[t];
    tp.base = base;
    tp.qLo = static_cast<int>(lo - active);
    tp.qHi = static_cast<int>(hi - active);
    if (tp.qLo < tp.qHi) {
      r.first = std::min(r.first, static_cast<int>(active[tp.qLo] + base));
      r.last = std::max(r.last, static_cast<int>(active[tp.qHi - 1] + base));
    }
  }
  work_ += row.n * static_cast<std::size_t>(nActive);
  return r;
}

PulseSlips::Range PulseSlips::forwardSums(const SlipStepSample& s, const double* prev, const int* active, int nActive,
                                          std::int64_t prevLo, std::int64_t shift, std::int64_t c, int win, double* cur,
                                          double slipFloor) {
  Range r{win, -1};
  if (nActive > 1 && rowsShared(s)) {
    rowsFor(s, active, 1, prevLo, c, slipFloor);  // the one row of every active state
    // every active state reads the same row (no channel of scope Pulse): the slips in the outer
    // loop, from the largest down, each over the active states in their order. A state i gets at
    // most one term per slip, from j = i - k + shift + H: as k falls j rises, so each cur[i]
    // sums the same terms in the same order as below (j increasing), to the last bit, in a loop
    // without the range test per pair
    const RowView& row = rows_[0];
    r = sharedTaps(active, nActive, shift, win, row);
    for (std::size_t t = row.n; t-- > 0;) {
      const Tap& tp = taps_[t];
      const double pk = row.v[t];
      for (int q = tp.qLo; q < tp.qHi; ++q) {
        const int j = active[q];
        cur[j + tp.base] += prev[j] * pk;
      }
    }
    work_ += static_cast<std::size_t>(std::max(0, r.last - r.first + 1));  // the emission there
    return r;
  }
  // the previous states in the outer loop, each over its row's non-zero slips (for each i the same
  // terms in the same order as state by state, less the zero ones: the same sums)
  rowsFor(s, active, nActive, prevLo, c, slipFloor);
  for (int q = 0; q < nActive; ++q) {
    const int j = active[q];
    const RowView& row = rows_[static_cast<std::size_t>(q)];
    const double pj = prev[j];
    const auto off = static_cast<std::int64_t>(j) - shift - h_;  // state of index 0
    for (std::size_t t = 0; t < row.n; ++t) {
      const int k = row.nz[t];
      const std::int64_t i = off + k;
      if (i < 0 || i >= win) {
        continue;
      }
      cur[i] += pj * row.v[t];
      r.first = std::min(r.first, static_cast<int>(i));
      r.last = std::max(r.last, static_cast<int>(i));
    }
    work_ += row.n;
  }
  work_ += static_cast<std::size_t>(std::max(0, r.last - r.first + 1));  // the emission there
  return r;
}

PulseSlips::Range PulseSlips::viterbiMaxima(const SlipStepSample& s, const double* prev, const int* active, int nActive,
                                            std::int64_t prevLo, std::int64_t shift, std::int64_t c, int win,
                                            double* cur, std::uint16_t* back, double slipFloor) {
  if (nActive > 1 && rowsShared(s)) {
    rowsFor(s, active, 1, prevLo, c, slipFloor);  // the one row of every active state
    // one row for every active state: the slips from the largest down, each over the active
    // states in their order, so each state's candidates arrive with j increasing as below (the
    // first of equal candidates wins the same)
    const RowView& row = rows_[0];
    const std::size_t w0 = work_;
    const Range r = sharedTaps(active, nActive, shift, win, row);
    work_ = w0;  // Viterbi's work is not counted
    for (std::size_t t = row.n; t-- > 0;) {
      const Tap& tp = taps_[t];
      const double pk = row.v[t];
      for (int q = tp.qLo; q < tp.qHi; ++q) {
        const int j = active[q];
        const std::int64_t i = j + tp.base;
        const double v = prev[j] * pk;
        if (v > cur[i]) {
          cur[i] = v;
          back[i] = static_cast<std::uint16_t>(j);
        }
      }
    }
    return r;
  }
  // the best predecessor of each state, the previous states in the outer loop over their rows'
  // non-zero slips (the first of equal candidates wins, as state by state)
  Range r{win, -1};
  rowsFor(s, active, nActive, prevLo, c, slipFloor);
  for (int q = 0; q < nActive; ++q) {
    const int j = active[q];
    const RowView& row = rows_[static_cast<std::size_t>(q)];
    const double pj = prev[j];
    const auto off = static_cast<std::int64_t>(j) - shift - h_;
    for (std::size_t t = 0; t < row.n; ++t) {
      const int k = row.nz[t];
      const std::int64_t i = off + k;
      if (i < 0 || i >= win) {
        continue;
      }
      const double v = pj * row.v[t];
      if (v > cur[i]) {
        cur[i] = v;
        back[i] = static_cast<std::uint16_t>(j);
      }
      r.first = std::min(r.first, static_cast<int>(i));
      r.last = std::max(r.last, static_cast<int>(i));
    }
  }
  return r;
}

}  // namespace rwtacho::analysis
