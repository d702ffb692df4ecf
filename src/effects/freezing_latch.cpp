// freezing_latch: the OBC's counter latch sometimes freezes for one sample: the OBC reads the
// counter value it read last time, so the sample's count is 0, and the next sample reads the
// counter as it is, so its count holds both samples' pulses ("0, then about twice the count").
//
// Forward model (simulator): each sample's latch freezes with probability p (the sample after a
// freeze, which catches up, does not freeze again).
// Model term (analysis): a slip channel of scope Sample, the one library effect that reads the
// sample's history (SlipSample::counts): a freeze loses every pulse of its sample
// (delta = +m); in a sample after a logged 0 the count catches up the pulses of the frozen
// sample (delta = -m', m' the frozen sample's pulses, near this sample's m).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

constexpr double kMaxP = 0.2;  // beyond one frozen sample in five: not a latch that freezes now and then
// A logged 0 is a freeze, not a slow wheel, only where the wheel passes pulses in every sample:
// the log's median count must reach this for the effect to be identifiable.
constexpr std::int64_t kMinMedianCount = 3;
constexpr std::int64_t kMinPulsesMoving = 2;  // a sample this busy had pulses in the sample before, too
// the catch-up's pulses of the frozen sample: this sample's m, or one either way (the count of a
// constant-speed wheel changes by at most one from one sample to the next)
constexpr double kCatchUpSame = 0.5;
constexpr double kCatchUpNeighbour = 0.25;
constexpr int kMaxRun = 2;  // up to this many frozen samples in a row ("0, 0, then three times the count")
// the engine's slip tables reach 5 times the channels' deltaSpread (slip_tables.cpp): this makes
// them reach the largest catch-up
constexpr double kEngineSpread = 5.0;

void add(int h, std::int64_t delta, double w, double* pmf) {
  if (delta >= -h && delta <= h) {
    pmf[h + delta] += w;
  }
}

/// The freeze half: no freeze (delta 0) or every pulse lost (delta m).
void addFreeze(std::int64_t m, double q, double w, int h, double* pmf) {
  add(h, 0, w * (1.0 - q), pmf);
  add(h, m, w * q, pmf);
}

/// The catch-up half: the frozen samples' m' pulses counted now (delta = -m'), m' about k times
/// this sample's m after k frozen samples.
void addCatchUp(int k, std::int64_t m, double w, int h, double* pmf) {
  const std::int64_t mm = k * m;
  add(h, -mm, w * kCatchUpSame, pmf);
  add(h, -(mm + 1), w * kCatchUpNeighbour, pmf);
  add(h, -std::max<std::int64_t>(mm - 1, 0), w * kCatchUpNeighbour, pmf);
}

/// How many zeros were logged just before sample n (up to kMaxRun): the table's only history.
int zerosBefore(const SlipSample& s) {
  int k = 0;
  while (s.counts != nullptr && k < kMaxRun && s.sample > static_cast<std::size_t>(k) &&
         s.counts[s.sample - 1 - static_cast<std::size_t>(k)] == 0) {
    ++k;
  }
  return k;
}

class LatchChannel final : public SlipChannel {
 public:
  double q = 1e-3;
  SlipScope scope() const override { return SlipScope::Sample; }
  // the table depends on the history only through the zeros logged just before: the engine
  // caches one table per count and run length, so a sample costs a lookup, not a table
  int historyClass(const SlipSample& s) const override { return zerosBefore(s); }
  void deltaPmfAt(const SlipSample& s, int h, double* pmf) const override {
    const std::int64_t m = std::max<std::int64_t>(s.truePulses, 0);
    const int k = zerosBefore(s);
    if (k == 0) {
      addFreeze(m, q, 1.0, h, pmf);
      return;
    }
    // after k logged zeros: freezes if a busy wheel passed pulses in them (else, with the
    // probability of a freeze, a slow wheel's zeros); the latch stays frozen (q) or catches up
    const double w = m >= kMinPulsesMoving ? 1.0 : q;
    add(h, m, w * q, pmf);
    addCatchUp(k, m, w * (1.0 - q), h, pmf);
    addFreeze(m, q, 1.0 - w, h, pmf);
  }
  // averaged over the samples: a freeze (delta +m) and its catch-up (delta -m), each with p
  void deltaPmf(std::int64_t m, double, int h, double* pmf) const override {
    const std::int64_t mm = std::max<std::int64_t>(m, 0);
    add(h, 0, 1.0 - 2.0 * q, pmf);
    add(h, mm, q, pmf);
    add(h, -mm, q, pmf);
  }
  // every sample may lose all its pulses or catch up kMaxRun samples' (the largest count, the
  // catch-up of a run, holds kMaxRun + 1 samples' pulses): the spread is a fraction of the count
  double deltaSpread(std::int64_t m, double) const override {
    return (static_cast<double>(std::max<std::int64_t>(m, 0)) + 2.0) * kMaxRun / (kMaxRun + 1) / kEngineSpread;
  }
};

/// Samples that read 0 between busy ones and are followed by about twice the count.
std::int64_t freezeSignatures(const std::vector<std::int64_t>& c, std::int64_t median) {
  std::int64_t n = 0;
  for (std::size_t i = 1; i + 1 < c.size(); ++i) {
    n += (c[i] == 0 && c[i - 1] > 0 && 2 * c[i + 1] >= 3 * median) ? 1 : 0;
  }
  return n;
}

std::int64_t medianCount(std::vector<std::int64_t> c) {
  if (c.empty()) {
    return 0;
  }
  const auto mid = c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2);
  std::nth_element(c.begin(), mid, c.end());
  return *mid;
}

class FreezingLatchTerm final : public TermBase<FreezingLatchTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("p")) {
      ch_.q = p.real("p", 0.0);
      fixed_ = true;
    }
    return "";
  }
  bool identifiable(const FitContext& ctx) const override {
    const std::int64_t med = medianCount(ctx.counts());
    return med >= kMinMedianCount && freezeSignatures(ctx.counts(), med) > 0;
  }
  void contribute(ModelSlots& s) override { s.slips.push_back(&ch_); }
  void fit(FitContext& ctx) override {
    const std::int64_t med = medianCount(ctx.counts());
    const double n = static_cast<double>(std::max<std::size_t>(ctx.samples(), 1));
    const double q0 = std::clamp(static_cast<double>(freezeSignatures(ctx.counts(), med)) / n, 1e-4, kMaxP);
    ch_.q = q0;
    ctx.refitStructure();
    // the grid's points two at a time, the second on a fork of the context when a thread is free
    ch_.q = fitScalarLogBeside(
        ctx, *this, [](ModelTerm& t, double x) { static_cast<FreezingLatchTerm&>(t).ch_.q = x; },
        std::max(1e-5, q0 / 30.0), std::min(kMaxP, q0 * 30.0), err_);
  }
  int degreesOfFreedom(int) const override { return fixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override { return {{"p", ch_.q, err_, "-"}}; }
  std::string evidence(const FitContext& ctx) const override {
    const std::int64_t med = medianCount(ctx.counts());
    std::ostringstream o;
    o.precision(3);
    o << freezeSignatures(ctx.counts(), med) << " samples read 0 pulses between busy ones (median count " << med
      << ") and the next sample read about twice the count: the counter's latch froze for one sample and caught "
         "up, with probability p = "
      << ch_.q << " per sample";
    return o.str();
  }

 private:
  LatchChannel ch_;
  double err_ = -1.0;
};

class FreezingLatch final : public Effect {
 public:
  std::string name() const override { return "freezing_latch"; }
  std::string summary() const override {
    return "the OBC's counter latch sometimes freezes for one sample, then catches up (a stuck latch, a missed "
           "read strobe)";
  }
  std::string signature() const override {
    return "a count of 0 among busy samples, and the next count about twice the usual: the cumulative count "
           "pauses for one sample and then rejoins the wheel";
  }
  std::vector<ParamSpec> params() const override {
    return {{"p", "-", "probability that a sample's latch freezes", ParamKind::Real, 0.0, kMaxP, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("p") ? "" : "freezing_latch: needs p=PROBABILITY";
  }
  void simCounts(const Params& p, const SimSetup& s, std::vector<std::int64_t>& counts) const override {
    Rng rng = Rng::forStream(s.seed, name());
    const double q = p.real("p", 0.0);
    for (std::size_t n = 0; n + 1 < counts.size(); ++n) {
      if (rng.bernoulli(q)) {
        counts[n + 1] += counts[n];
        counts[n] = 0;
        ++n;  // the catch-up sample reads the counter as it is
      }
    }
  }
  std::unique_ptr<ModelTerm> makeTerm() const override { return std::make_unique<FreezingLatchTerm>(*this); }
};

}  // namespace

const Effect& freezingLatchEffect() {
  static const FreezingLatch e;
  return e;
}

}  // namespace rwtacho::effects
