// Slip tables by pulse (see pulse_slips.hpp).
#include "pulse_slips.hpp"

#include <algorithm>
#include <cstdlib>

namespace rwtacho::analysis {

namespace {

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
  for (const auto* ch : slips_) {
    const effects::SlipScope sc = ch->scope();
    active_ = active_ || sc != effects::SlipScope::Count;
    cacheable_ = cacheable_ && sc != effects::SlipScope::Sample;
  }
  h_ = halfWidth;
  floorSlips_ = floorSlips;
  p_ = std::max(pulsesPerRev, 1);
  ts_ = tsSec;
  floor_ = -1.0;
  pmfCache_.clear();
  transCache_.clear();
  const auto width = static_cast<std::size_t>(2 * h_ + 1);
  pmfOut_.assign(width, 0.0);
  one_.assign(width, 0.0);
  conv_.assign(width, 0.0);
}

void PulseSlips::checkFloor(double slipFloor) {
  if (slipFloor != floor_) {
    pmfCache_.clear();
    transCache_.clear();
    floor_ = slipFloor;
  }
}

std::uint64_t PulseSlips::key(std::int64_t a, std::int64_t firstPulse) const {
  // a >= -H (a count or a number of pulses, shifted to be non-negative) and the pulse mod P
  return static_cast<std::uint64_t>(a + h_) * static_cast<std::uint64_t>(p_) +
         static_cast<std::uint64_t>(floorMod(firstPulse, p_));
}

void PulseSlips::compute(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses, double slipFloor,
                         double* out) {
  const int h = h_;
  const auto width = static_cast<std::size_t>(2 * h + 1);
  std::fill(out, out + width, 0.0);
  out[h] = 1.0;
  effects::SlipSample ss;
  ss.sample = s.sample;
  ss.tSec = s.tSec;
  ss.firstPulse = firstPulse;
  ss.truePulses = truePulses;
  ss.pulsesPerRev = p_;
  ss.tsSec = ts_;
  ss.counts = s.counts;
  for (const auto* ch : slips_) {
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
  // the floor of the count-only tables (slip_tables.cpp, slipPmf): an unexplained slip of up to
  // floorSlips pulses either way
  const double keep = 1.0 - slipFloor * 2.0 * floorSlips_;
  for (int i = -h; i <= h; ++i) {
    double& p = out[i + h];
    p = keep * p + ((i != 0 && std::abs(i) <= floorSlips_) ? slipFloor : 0.0);
  }
}

const double* PulseSlips::pmf(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t truePulses,
                              double slipFloor) {
  checkFloor(slipFloor);
  const std::int64_t m = std::max<std::int64_t>(truePulses, 0);
  if (!cacheable_) {
    compute(s, firstPulse, m, slipFloor, pmfOut_.data());
    return pmfOut_.data();
  }
  std::vector<double>& row = pmfCache_[key(m, firstPulse)];
  if (row.empty()) {
    row.resize(static_cast<std::size_t>(2 * h_ + 1));
    compute(s, firstPulse, m, slipFloor, row.data());
  }
  return row.data();
}

const double* PulseSlips::transitions(const SlipStepSample& s, std::int64_t firstPulse, std::int64_t c,
                                      double slipFloor, int slot) {
  checkFloor(slipFloor);
  const auto width = static_cast<std::size_t>(2 * h_ + 1);
  std::vector<double>* out = nullptr;
  if (cacheable_) {
    out = &transCache_[key(c, firstPulse)];
    if (!out->empty()) {
      return out->data();
    }
  } else {
    if (transOut_.size() <= static_cast<std::size_t>(slot)) {
      transOut_.resize(static_cast<std::size_t>(slot) + 1);
    }
    out = &transOut_[static_cast<std::size_t>(slot)];
  }
  out->assign(width, 0.0);
  for (int d = -h_; d <= h_; ++d) {
    const std::int64_t mTrue = c + d;
    if (mTrue >= 0) {
      (*out)[static_cast<std::size_t>(d + h_)] = pmf(s, firstPulse, mTrue, slipFloor)[d + h_];
    }
  }
  return out->data();
}

void PulseSlips::rowsFor(const SlipStepSample& s, const int* active, int nActive, std::int64_t prevLo, std::int64_t c,
                         double slipFloor) {
  rows_.resize(static_cast<std::size_t>(nActive));
  for (int q = 0; q < nActive; ++q) {
    rows_[static_cast<std::size_t>(q)] = transitions(s, prevLo + active[q] + 1, c, slipFloor, q);
  }
}

double PulseSlips::forwardStep(const SlipStepSample& s, const double* prev, const int* active, int nActive,
                               std::int64_t prevLo, std::int64_t shift, std::int64_t c, int win, const double* e,
                               double* cur, double slipFloor) {
  rowsFor(s, active, nActive, prevLo, c, slipFloor);
  double sum = 0.0;
  for (int i = 0; i < win; ++i) {
    double acc = 0.0;
    for (int q = 0; q < nActive; ++q) {
      const int j = active[q];
      const std::int64_t delta = shift + i - j;
      if (delta < -h_ || delta > h_) {
        continue;
      }
      acc += prev[j] * rows_[static_cast<std::size_t>(q)][delta + h_];
    }
    cur[i] = acc * e[i];
    sum += cur[i];
  }
  return sum;
}

double PulseSlips::viterbiStep(const SlipStepSample& s, const double* prev, const int* active, int nActive,
                               std::int64_t prevLo, std::int64_t shift, std::int64_t c, int win, const double* e,
                               double* cur, std::uint16_t* back, int fallback, double slipFloor) {
  rowsFor(s, active, nActive, prevLo, c, slipFloor);
  double mx = 0.0;
  for (int i = 0; i < win; ++i) {
    double bestV = 0.0;
    int bestJ = fallback;
    for (int q = 0; q < nActive; ++q) {
      const int j = active[q];
      const std::int64_t delta = shift + i - j;
      if (delta < -h_ || delta > h_) {
        continue;
      }
      const double v = prev[j] * rows_[static_cast<std::size_t>(q)][delta + h_];
      if (v > bestV) {
        bestV = v;
        bestJ = j;
      }
    }
    cur[i] = bestV * e[i];
    mx = std::max(mx, cur[i]);
    back[i] = static_cast<std::uint16_t>(bestJ);
  }
  return mx;
}

}  // namespace rwtacho::analysis
