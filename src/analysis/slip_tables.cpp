// The slip tables: each sample's slip pmf and transition row, convolved from the slip channels.
#include <algorithm>
#include <cmath>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

namespace {
// The slip tables cover delta = -H..H, H = kBaseHalfWidth + kSlipWindowSpread * (the channels'
// deltaSpread: mean plus spread); the window of states only kBaseHalfWidth + 1 + kSlipStateSd
// standard deviations of the slip either side of its mean (prepareSlips()).
constexpr double kSlipWindowSpread = 5.0;
constexpr double kSlipStateSd = 5.0;
constexpr double kNominalSlipFloor = 1e-6;  // prepareSlips(): the floor of the row that sizes the window
}  // namespace

/// The slip pmf of `truePulses` pulses, pmf[delta + H] for delta = -H..H, cached by count.
const double* slipPmf(Engine::Impl& m, std::int64_t truePulses, double slipFloor) {
  const int h = m.deltaHalf;
  const std::size_t width = static_cast<std::size_t>(2 * h + 1);
  const std::size_t row = m.slots.slips.empty() ? 0U : static_cast<std::size_t>(std::max<std::int64_t>(truePulses, 0));
  if (row >= m.pmfFilled.size()) {
    m.pmfFilled.resize(row + 1, 0);
    m.pmfFlat.resize((row + 1) * width, 0.0);
    m.pmfMean.resize(row + 1, 0.0);
  }
  double* pmf = m.pmfFlat.data() + row * width;
  if (m.pmfFilled[row] != 0) {
    return pmf;
  }
  std::fill(pmf, pmf + width, 0.0);
  pmf[h] = 1.0;
  std::vector<double> one(width);
  std::vector<double> conv(width);
  for (const auto* ch : m.slots.slips) {
    std::fill(one.begin(), one.end(), 0.0);
    ch->deltaPmf(static_cast<std::int64_t>(row), m.ts, h, one.data());
    std::fill(conv.begin(), conv.end(), 0.0);
    for (int i = -h; i <= h; ++i) {
      const double a = pmf[i + h];
      if (a == 0.0) {
        continue;
      }
      for (int j = -h; j <= h; ++j) {
        const int k = i + j;
        if (k >= -h && k <= h) {
          conv[static_cast<std::size_t>(k + h)] += a * one[static_cast<std::size_t>(j + h)];
        }
      }
    }
    std::copy(conv.begin(), conv.end(), pmf);
  }
  // floor: an unexplained slip of up to kBaseHalfWidth pulses either way
  const double keep = 1.0 - slipFloor * 2.0 * kBaseHalfWidth;
  double mean = 0.0;
  for (int i = -h; i <= h; ++i) {
    double& p = pmf[i + h];
    p = keep * p + ((i != 0 && std::abs(i) <= kBaseHalfWidth) ? slipFloor : 0.0);
    mean += i * p;
  }
  m.pmfMean[row] = mean;
  m.pmfFilled[row] = 1;
  return pmf;
}

void prepareSlips(Engine::Impl& m) {
  double spread = 0.0;
  std::int64_t maxCount = 0;
  for (auto c : m.countsEff) {
    maxCount = std::max(maxCount, c);
  }
  for (const auto* ch : m.slots.slips) {
    spread += ch->deltaSpread(maxCount + 2, m.ts);
  }
  m.deltaHalf = kBaseHalfWidth + static_cast<int>(std::ceil(kSlipWindowSpread * spread));
  m.pulseSlips.prepare(m.slots.slips, m.deltaHalf, kBaseHalfWidth, m.P, m.ts);
  m.pmfFilled.clear();
  m.pmfFlat.clear();
  m.pmfMean.clear();
  m.transFilled.clear();
  m.transFlat.clear();
  m.stateHalf = m.deltaHalf;
  if (m.slots.slips.empty() || m.fullSlipWindow) {
    return;
  }
  // A channel of scope Sample may move one sample by its whole spread (a latch that freezes
  // loses every pulse of its sample): its slips are not near their mean, so every state of the
  // tables stays in the window.
  for (const auto* ch : m.slots.slips) {
    if (ch->scope() == effects::SlipScope::Sample) {
      return;
    }
  }
  // The window of states is centred on the expected slip (runForward), so it needs to span the
  // slip's spread about its mean, not the mean itself: at 150 pulses per sample a loss rate of a
  // few percent moves the mean by several pulses while the spread stays near its square root.
  // The standard deviation of the widest table (the largest count) sets the width; the states
  // left out carry the slip distribution's mass beyond kSlipStateSd standard deviations (the
  // bound in docs/analysis.md, checked against the full window in tests/analysis/test_engine.cpp).
  const double* pmf = slipPmf(m, maxCount + 2, kNominalSlipFloor);
  const std::size_t row = static_cast<std::size_t>(maxCount + 2);
  const double mean = m.pmfMean[row];
  double var = 0.0;
  for (int i = -m.deltaHalf; i <= m.deltaHalf; ++i) {
    var += (i - mean) * (i - mean) * pmf[i + m.deltaHalf];
  }
  const int w = kBaseHalfWidth + 1 + static_cast<int>(std::ceil(kSlipStateSd * std::sqrt(std::max(var, 0.0))));
  m.stateHalf = std::min(m.deltaHalf, w);
  m.pmfFilled.clear();  // the row above used a nominal floor: rebuild with the caller's
  m.pmfFlat.clear();
  m.pmfMean.clear();
}

double expectedDelta(Engine::Impl& m, std::int64_t c, double slipFloor) {
  if (m.slots.slips.empty()) {
    return 0.0;
  }
  (void)slipPmf(m, c, slipFloor);
  return m.pmfMean[static_cast<std::size_t>(std::max<std::int64_t>(c, 0))];
}

/// The slip channels' own expected |delta| for a sample with c true pulses (no floor): the
/// exposure against which the report tests where the slips on the most likely path fall.
double expectedAbsSlip(const Engine::Impl& m, std::int64_t c) {
  const int h = m.deltaHalf;
  std::vector<double> pmf(static_cast<std::size_t>(2 * h + 1));
  double mean = 0.0;
  for (const auto* ch : m.slots.slips) {
    std::fill(pmf.begin(), pmf.end(), 0.0);
    ch->deltaPmf(c, m.ts, h, pmf.data());
    for (int i = -h; i <= h; ++i) {
      mean += std::abs(i) * pmf[static_cast<std::size_t>(i + h)];
    }
  }
  return mean;
}

/// The transition probabilities of one sample with logged count c: trans[delta + H] =
/// P(delta | c + delta true pulses) for delta = -H..H (0 where c + delta < 0). Cached by count
/// (they depend on nothing else), so the forward and Viterbi inner loops read a table.
const double* transitions(Engine::Impl& m, std::int64_t c, bool uniform, const double* t0, double slipFloor,
                          std::vector<double>& scratch) {
  const int h = m.deltaHalf;
  const std::size_t width = static_cast<std::size_t>(2 * h + 1);
  const bool cached = c >= 0 && c < kTransitionCacheCounts;
  double* trans = scratch.data();
  if (cached) {
    const auto row = static_cast<std::size_t>(c);
    if (row >= m.transFilled.size()) {
      m.transFilled.resize(row + 1, 0);
      m.transFlat.resize((row + 1) * width, 0.0);
    }
    trans = m.transFlat.data() + row * width;
    if (m.transFilled[row] != 0) {
      return trans;
    }
    m.transFilled[row] = 1;
  }
  for (int d = -h; d <= h; ++d) {
    const std::int64_t mTrue = c + d;
    double v = 0.0;
    if (mTrue >= 0) {
      v = uniform ? t0[d + h] : slipPmf(m, mTrue, slipFloor)[d + h];
    }
    trans[static_cast<std::size_t>(d + h)] = v;
  }
  return trans;
}

}  // namespace rwtacho::analysis
