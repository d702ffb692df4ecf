// Captured-edge stream of the task (include/rwtacho/core/edge_track.hpp).
#include "rwtacho/core/edge_track.hpp"

#include "rwtacho/core/interval_speed.hpp"
#include "rwtacho/core/wide_math.hpp"
#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

namespace {
constexpr std::uint64_t kRebaseTicks = std::uint64_t{1} << 39;
constexpr std::uint32_t kBoundaries = std::uint32_t{calcfg::kMaxWindow} + 1U;
constexpr std::uint32_t kMaxRun = 0x7FFFFFFFU;
static_assert(std::uint64_t{calcfg::kMaxPulses} * (kRebaseTicks + calcfg::kMaxIntervalTicks) < (std::uint64_t{1} << 62),
              "revolution sum overflows");

constexpr std::uint64_t absDiffU(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; }

// 12 mean((i - i_c)^2) over i = 0..P-1 with i_c = P/2: P^2 + 2 (even P), P^2 - 1 (odd P)
constexpr std::uint64_t meanSquareTimes12(std::uint32_t pulses) {
  const std::uint64_t sq = std::uint64_t{pulses} * pulses;
  return (pulses % 2U == 0U) ? sq + 2U : sq - 1U;
}
static_assert(meanSquareTimes12(2U) == 6U && meanSquareTimes12(3U) == 8U, "mean square of the window");
}  // namespace

void EdgeTrack::configure(const EdgeTrackConfig& c, PulsePositions* positions) {
  cfg_ = c;
  if (cfg_.pulsesPerRev < 1U) {
    cfg_.pulsesPerRev = 1U;
  }
  if (cfg_.pulsesPerRev > calcfg::kMaxPulses) {
    cfg_.pulsesPerRev = calcfg::kMaxPulses;
  }
  if (cfg_.periodTicksNum == 0U) {
    cfg_.periodTicksNum = 1U;
  }
  positions_ = positions;
  clock_.configure(c.timerBits);
  reset();
}

void EdgeTrack::reset() {
  seqPrimed_ = false;
  expectedSeq_ = 0U;
  // the first forward edge is pulse 0
  gapNo_ = -1;
  gapPulse_ = static_cast<std::uint16_t>(cfg_.pulsesPerRev - 1U);
  epoch_ = 0U;
  haveDir_ = false;
  serial_ = 0U;
  health_ = PulseHealthStatus{0U, 0U, 0U, 0U, PulseFault::None, 0U, 0U, 0U, 0U};
  resync();
}

void EdgeTrack::resync() {
  clock_.reset();
  pending_ = false;
  recorded_ = 0U;
  run_ = 0U;
  prevGapTicks_ = 0U;
  base_ = 0U;
  sumTicks_ = 0U;
  head_ = 0U;
  filled_ = 0U;
  for (std::uint32_t i = 0U; i < kBoundaries; ++i) {
    boundaries_[i].valid = false;
  }
  epoch_ = static_cast<std::uint16_t>(epoch_ + 1U);  // no angle across the resync
}

void EdgeTrack::advance(std::uint32_t pulses) {
  const std::uint32_t p = cfg_.pulsesPerRev;
  const std::uint32_t step = pulses % p;
  if (dir_ == Rotation::Forward) {
    gapNo_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(gapNo_) + pulses);
    gapPulse_ = static_cast<std::uint16_t>((gapPulse_ + step) % p);
  } else {
    gapNo_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(gapNo_) - pulses);
    gapPulse_ = static_cast<std::uint16_t>((gapPulse_ + p - step) % p);
  }
}

std::uint64_t EdgeTrack::accelMarginQ16(std::uint64_t gapTicks) const {
  // the gap in periods, Q16; beyond 16 periods the margin saturates (no ratio check that slow)
  constexpr std::uint64_t kOne = fx::kOne;
  const std::uint64_t periodsQ16 = wide::mulDivCeil(gapTicks, PeriodTicks::kDen * kOne, cfg_.periodTicksNum);
  if (periodsQ16 > 16U * kOne) {
    return 4U * kOne;
  }
  // consecutive gaps' mean speeds differ by at most a dt, i.e. by a dt^2 / g relative (g >= 0.8
  // spacing for any theta_e the health check is meant for): 5/4 a dt^2, a in counts per period^2
  // (Q16), dt in periods (Q16)
  const std::uint64_t sq = (periodsQ16 * periodsQ16 + kOne - 1U) >> fx::kFracBits;       // Q16, <= 2^24
  const std::uint64_t m = wide::mulShrCeil(5U * cfg_.accelQ16, sq, fx::kFracBits + 2U);  // / (4 kOne)
  return m > 4U * kOne ? 4U * kOne : m;
}

bool EdgeTrack::limitsFor(std::uint16_t lastPulse, std::uint64_t accelMargin, RatioLimits& structural,
                          RatioLimits* learned, std::uint64_t& expectedQ16) const {
  const std::uint32_t p = cfg_.pulsesPerRev;
  expectedQ16 = fx::kOne;
  const std::uint32_t l = lastPulse;
  const std::uint32_t lm = (l + p - 1U) % p;
  const std::uint32_t lp = (l + 1U) % p;
  // the e-centred limits only where the gaps are not learned (they are replaced otherwise)
  if (positions_ == nullptr || p < 3U || !positions_->converged(l) || !positions_->converged(lm) ||
      !positions_->converged(lp)) {
    structural = structuralLimits(fx::kOne, cfg_.eQ16, cfg_.healthMarginQ16 + accelMargin);
    return false;
  }
  const std::int64_t one = fx::kOne;
  const std::int64_t below = one + positions_->offsetQ16(l) - positions_->offsetQ16(lm);  // gap lm -> l
  const std::int64_t above = one + positions_->offsetQ16(lp) - positions_->offsetQ16(l);  // gap l -> lp
  const std::int64_t prev = dir_ == Rotation::Forward ? below : above;
  const std::int64_t cur = dir_ == Rotation::Forward ? above : below;
  if (prev <= 0 || cur <= 0) {
    structural = structuralLimits(fx::kOne, cfg_.eQ16, cfg_.healthMarginQ16 + accelMargin);
    return false;
  }
  std::uint64_t err = positions_->positionErrQ16(l);
  const std::uint64_t em = positions_->positionErrQ16(lm);
  const std::uint64_t ep = positions_->positionErrQ16(lp);
  err = em > err ? em : err;
  err = ep > err ? ep : err;
  const std::uint64_t ratio =
      wide::mulDivFloor(static_cast<std::uint64_t>(cur), fx::kOne, static_cast<std::uint64_t>(prev));
  expectedQ16 = ratio;
  structural = structuralLimits(ratio, cfg_.eQ16, cfg_.healthMarginQ16 + accelMargin);
  // With the gaps known, a missing pulse adds a whole gap and a spurious edge removes at least
  // part of one: halfway (x1.5, x0.5 of the expected ratio, widened by the acceleration) tells
  // them apart whatever e is, where the e-centred band alone no longer can (low speed, large e).
  const RatioLimits halfway = learnedLimits(ratio, fx::kOne / 2U + accelMargin);
  const std::uint64_t halfLo = wide::mulDivFloor(ratio, fx::kOne, 2U * (fx::kOne + accelMargin));
  structural.hiQ16 = halfway.hiQ16 < structural.hiQ16 ? halfway.hiQ16 : structural.hiQ16;
  structural.loQ16 = halfLo > structural.loQ16 ? halfLo : structural.loQ16;
  if (learned != nullptr) {
    *learned = learnedLimits(ratio, cfg_.learnedMarginQ16 + accelMargin + 4U * err);
  }
  return true;
}

std::uint64_t EdgeTrack::stillHiFloor(std::uint64_t expectedQ16) const {
  // limitsFor(.., 0, ..) gives hi = min(ceil(r (1+e)(1+m)/(1-e)) with r and e clamped as
  // structuralLimits clamps them, and, learned, ceil(1.5 r)); (1+x)/(1-x) >= 1 + 2x, so
  // hi >= r' + min(r'/2, floor(2 r' e'))
  constexpr std::uint64_t kOne = fx::kOne;
  const std::uint64_t r = expectedQ16 > 4U * kOne ? 4U * kOne : expectedQ16;
  const std::uint64_t e = cfg_.eQ16 >= kOne ? kOne - 1U : cfg_.eQ16;
  const std::uint64_t rise = (2U * r * e) >> fx::kFracBits;  // r < 2^19, e < 2^16
  return r + (rise < r / 2U ? rise : r / 2U);
}

void EdgeTrack::onEdge(const CapturedEdge& e) {
  const std::uint64_t t = clock_.extend(e.captureTicks);
  if (seqPrimed_ && e.seq != expectedSeq_) {
    const std::uint32_t missing = e.seq - expectedSeq_;  // wrapping
    if (missing >= 0x80000000U) {
      return;  // older than what was already taken: not this sample's edge
    }
    // The ring dropped these edges' timestamps; the pulses were still there.
    health_.droppedEdges += missing;
    advance(missing);
    run_ = 0U;
  }
  seqPrimed_ = true;
  expectedSeq_ = e.seq + 1U;
  if (haveDir_ && dir_ != lastDir_) {
    run_ = 0U;
    prevGapTicks_ = 0U;
    epoch_ = static_cast<std::uint16_t>(epoch_ + 1U);
  }
  if (dir_ != lastDir_ || run_ < 2U) {
    pending_ = false;  // a reversal or a broken chain: no two neighbours to judge against
  }
  haveDir_ = true;
  lastDir_ = dir_;

  if (pending_) {
    pending_ = false;
    const std::uint64_t tm = history(0U).timeTicks - history(1U).timeTicks;
    if (deadPulseAgainstBothNeighbours(pendingPrevGap_, tm, t - history(0U).timeTicks)) {
      confirmPendingMissing();
    }
  }

  bool singleGap = run_ >= 1U;
  if (run_ >= 1U) {
    bool candidate = false;
    const EdgeRecord& last = history(0U);
    const std::uint64_t dt = t - last.timeTicks;
    if (prevGapTicks_ != 0U) {
      RatioLimits structural{0U, 0U};
      RatioLimits learned{0U, 0U};
      std::uint64_t expected = 0U;
      const bool isLearned = limitsFor(last.pulse, accelMarginQ16(prevGapTicks_), structural, &learned, expected);
      const IntervalRatio ratio = intervalRatio(dt, prevGapTicks_);
      const IntervalVerdict v = classifyRatio(ratio, structural, isLearned ? &learned : nullptr);
      // Long enough to be a dead pulse at constant speed, though the acceleration allows it:
      // judged again against the next interval too (and meanwhile nothing is relearned). The
      // acceleration-free limits only when the ratio may lie above them.
      if ((v.fault == PulseFault::None || v.fault == PulseFault::Moved) && ratio.lo > stillHiFloor(expected)) {
        RatioLimits still{0U, 0U};
        static_cast<void>(limitsFor(last.pulse, 0U, still, nullptr, expected));
        candidate = classifyRatio(ratio, still, nullptr).fault == PulseFault::Missing;
      }
      if (v.fault == PulseFault::Moved && !candidate) {
        // within theta_e but not where it was learned: relearn both ends of the gap
        ++health_.movedPulses;
        positions_->forget(last.pulse);
        positions_->forget(dir_ == Rotation::Forward ? (last.pulse + 1U) % cfg_.pulsesPerRev
                                                     : (last.pulse + cfg_.pulsesPerRev - 1U) % cfg_.pulsesPerRev);
      }
      if (v.fault == PulseFault::Spurious) {
        ++health_.spuriousEdges;
        health_.firstFaultEdge = health_.faults == 0U ? e.seq : health_.firstFaultEdge;
        ++health_.faults;
        health_.lastFault = PulseFault::Spurious;
        health_.lastFaultPulse = last.pulse;
        health_.lastFaultEdge = e.seq;
        return;  // not a pulse: the next interval is measured from the last healthy edge
      }
      if (v.fault == PulseFault::Missing) {
        const std::uint32_t p = cfg_.pulsesPerRev;
        health_.missingPulses += v.missing;
        health_.firstFaultEdge = health_.faults == 0U ? e.seq : health_.firstFaultEdge;
        ++health_.faults;
        health_.lastFault = PulseFault::Missing;
        health_.lastFaultPulse =
            static_cast<std::uint16_t>(dir_ == Rotation::Forward ? (last.pulse + 1U) % p : (last.pulse + p - 1U) % p);
        health_.lastFaultEdge = e.seq;
        advance(v.missing);
        singleGap = false;
      }
    }
    if (singleGap) {
      pending_ = candidate;
      pendingPrevGap_ = prevGapTicks_;
      pendingSeq_ = e.seq;
      prevGapTicks_ = dt;
    }
  }
  record(t, singleGap);
}

void EdgeTrack::gapBounds(std::uint16_t from, std::uint64_t& lo, std::uint64_t& hi) const {
  const std::uint32_t p = cfg_.pulsesPerRev;
  const bool fwd = dir_ == Rotation::Forward;
  const std::uint32_t to = fwd ? (from + 1U) % p : (from + p - 1U) % p;
  lo = cfg_.eQ16 < fx::kOne ? fx::kOne - cfg_.eQ16 : 0U;
  hi = fx::kOne + cfg_.eQ16;
  if (positions_ == nullptr || p < 2U || !positions_->converged(from) || !positions_->converged(to)) {
    return;
  }
  // forward the gap is 1 + d_to - d_from; in reverse (to = from - 1) it is 1 + d_from - d_to
  const std::int64_t d = static_cast<std::int64_t>(positions_->offsetQ16(to)) - positions_->offsetQ16(from);
  const std::int64_t g = static_cast<std::int64_t>(fx::kOne) + (fwd ? d : -d);
  const auto err = static_cast<std::int64_t>(positions_->positionErrQ16(from) + positions_->positionErrQ16(to));
  const std::int64_t l = g - err;
  const std::int64_t h = g + err;
  lo = l > static_cast<std::int64_t>(lo) ? static_cast<std::uint64_t>(l) : lo;  // never beyond e
  hi = h > 0 && static_cast<std::uint64_t>(h) < hi ? static_cast<std::uint64_t>(h) : hi;
}

bool EdgeTrack::deadPulseAgainstBothNeighbours(std::uint64_t t1, std::uint64_t tm, std::uint64_t t3) const {
  // Speeds in Q16 spacings per period, times in timer ticks (each known to one tick). A gap
  // covered at mean speed v1 over t1 ends at a speed >= v1 - a t1 / 2; the same for the gap
  // after (v3 over t3, from its start). In between, |dv/dt| <= a keeps the speed above
  // max(s1 - a t, s3 - a (tm - t)) (the V a slow-down and speed-up at the bound draws). A healthy
  // one-gap interval needs gap_m / tm at least that V's mean; below it, tm spans a dead pulse.
  if (t1 < 2U || tm < 2U || t3 < 2U || t1 > calcfg::kMaxIntervalTicks || tm > calcfg::kMaxIntervalTicks ||
      t3 > calcfg::kMaxIntervalTicks) {
    return false;
  }
  const std::uint32_t p = cfg_.pulsesPerRev;
  const bool fwd = dir_ == Rotation::Forward;
  const std::uint16_t b = history(1U).pulse;  // the edge before the pending one
  const auto prevOf = [p, fwd](std::uint32_t k) {
    return static_cast<std::uint16_t>(fwd ? (k + p - 1U) % p : (k + 1U) % p);
  };
  const auto nextOf = [p, fwd](std::uint32_t k) {
    return static_cast<std::uint16_t>(fwd ? (k + 1U) % p : (k + p - 1U) % p);
  };
  std::uint64_t g1Lo = 0U;
  std::uint64_t g1Hi = 0U;
  std::uint64_t gmLo = 0U;
  std::uint64_t gmHi = 0U;
  std::uint64_t g3Lo = 0U;
  std::uint64_t g3Hi = 0U;
  gapBounds(prevOf(b), g1Lo, g1Hi);
  gapBounds(b, gmLo, gmHi);
  gapBounds(nextOf(b), g3Lo, g3Hi);  // the healthy hypothesis: the pending edge is b + 1
  constexpr std::uint64_t kUs = PeriodTicks::kDen;
  const std::uint64_t num = cfg_.periodTicksNum;
  const auto speedLo = [num](std::uint64_t g, std::uint64_t ticks) {
    return static_cast<std::int64_t>(wide::mulDivFloor(g, num, ticks * kUs));
  };
  const auto driftHi = [this, num](std::uint64_t ticks) {  // a * ticks, Q16 spacings per period
    return static_cast<std::int64_t>(wide::mulDivCeil(cfg_.accelQ16, ticks * kUs, num));
  };
  const std::int64_t s1 = speedLo(g1Lo, t1 + 1U) - driftHi(t1 + 1U) / 2 - 1;
  const std::int64_t s3 = speedLo(g3Lo, t3 + 1U) - driftHi(t3 + 1U) / 2 - 1;
  if (s1 <= 0 || s3 <= 0) {
    return false;  // the bound allows the wheel to stop: nothing to conclude
  }
  // Lowest mean of max(s1 - a t, s3 - a (tm - t)) over tm, with A = a tm and D = s1 - s3:
  // (s1 + s3)/2 - A/4 + D^2/(4A) when |D| < A, else max(s1, s3) - A/2 (monotone: rises with s1
  // and s3, falls with A, so the lower bounds of s and the upper bound of A keep it a bound).
  const std::int64_t a = driftHi(tm + 1U);
  const std::int64_t d = s1 - s3;
  const auto absD = static_cast<std::uint64_t>(d < 0 ? -d : d);
  std::int64_t floorMean = 0;
  if (a <= 0) {
    floorMean = s1 < s3 ? s1 : s3;
  } else if (absD >= static_cast<std::uint64_t>(a)) {
    floorMean = (s1 > s3 ? s1 : s3) - a / 2 - 1;
  } else {
    const auto sq = static_cast<std::int64_t>(wide::mulDivFloor(absD, absD, 4U * static_cast<std::uint64_t>(a)));
    floorMean = (s1 + s3) / 2 - (a + 3) / 4 + sq - 1;
  }
  const auto midHi = static_cast<std::int64_t>(wide::mulDivCeil(gmHi, num, (tm - 1U) * kUs));
  return midHi < floorMean;
}

void EdgeTrack::confirmPendingMissing() {
  // The pending edge is one pulse further on than numbered: renumber it and restart the chain
  // at it (the interval before it was two gaps, not one).
  const std::uint32_t p = cfg_.pulsesPerRev;
  EdgeRecord& r = history_[(serial_ - 1U) & (calcfg::kEdgeHistory - 1U)];
  const std::uint16_t dead = r.pulse;
  if (dir_ == Rotation::Forward) {
    r.pulseNo = static_cast<std::int32_t>(static_cast<std::uint32_t>(r.pulseNo) + 1U);
    r.pulse = static_cast<std::uint16_t>((r.pulse + 1U) % p);
  } else {
    r.pulseNo = static_cast<std::int32_t>(static_cast<std::uint32_t>(r.pulseNo) - 1U);
    r.pulse = static_cast<std::uint16_t>((r.pulse + p - 1U) % p);
  }
  advance(1U);
  health_.missingPulses += 1U;
  health_.firstFaultEdge = health_.faults == 0U ? pendingSeq_ : health_.firstFaultEdge;
  ++health_.faults;
  health_.lastFault = PulseFault::Missing;
  health_.lastFaultPulse = dead;
  health_.lastFaultEdge = pendingSeq_;
  run_ = 1U;
  base_ = r.timeTicks;
  sumTicks_ = 0U;
  prevGapTicks_ = pendingPrevGap_;
}

void EdgeTrack::record(std::uint64_t t, bool singleGap) {
  const std::uint32_t p = cfg_.pulsesPerRev;
  EdgeRecord r{t, 0, 0U, epoch_};
  if (dir_ == Rotation::Forward) {
    r.pulseNo = static_cast<std::int32_t>(static_cast<std::uint32_t>(gapNo_) + 1U);
    r.pulse = static_cast<std::uint16_t>((gapPulse_ + 1U) % p);
    gapNo_ = r.pulseNo;
    gapPulse_ = r.pulse;
  } else {
    r.pulseNo = gapNo_;
    r.pulse = gapPulse_;
    gapNo_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(gapNo_) - 1U);
    gapPulse_ = static_cast<std::uint16_t>((gapPulse_ + p - 1U) % p);
  }
  if (!singleGap) {
    run_ = 0U;  // the interval to this edge is not one gap: the chain restarts here
  }
  history_[serial_ & (calcfg::kEdgeHistory - 1U)] = r;
  ++serial_;
  recorded_ = recorded_ < calcfg::kEdgeHistory ? recorded_ + 1U : recorded_;
  run_ = run_ < kMaxRun ? run_ + 1U : run_;

  // Sum of (t - base) over the last min(run, P) edges, for the revolution mean time.
  if (run_ == 1U) {
    base_ = t;
    sumTicks_ = 0U;
  }
  sumTicks_ += t - base_;
  if (run_ > p) {
    sumTicks_ -= history(p).timeTicks - base_;
  }
  if (t - base_ > kRebaseTicks) {
    const std::uint32_t n = run_ < p ? run_ : p;
    const std::uint64_t newBase = history(n - 1U).timeTicks;
    sumTicks_ -= std::uint64_t{n} * (newBase - base_);
    base_ = newBase;
  }
  if (learn_ && positions_ != nullptr && run_ >= 3U * p + 1U && !pending_) {
    measure();
  }
}

void EdgeTrack::measure() {
  const std::uint32_t p = cfg_.pulsesPerRev;
  const std::uint32_t ic = p / 2U;  // middle edge, index in oldest-to-newest order
  const EdgeRecord& c = history(p - 1U - ic);
  const std::uint64_t tRev = history(0U).timeTicks - history(p).timeTicks;
  const std::uint64_t tRevPrev = history(p).timeTicks - history(2U * p).timeTicks;
  const std::uint64_t tRevPrev2 = history(2U * p).timeTicks - history(3U * p).timeTicks;
  if (tRev < 2U || tRev > calcfg::kMaxIntervalTicks || tRevPrev > calcfg::kMaxIntervalTicks ||
      tRevPrev2 > calcfg::kMaxIntervalTicks) {
    return;
  }
  // P (t_c - mean t) = P (t_c - base) - sum(t - base), exact in ticks
  const std::uint64_t scaled = std::uint64_t{p} * (c.timeTicks - base_);
  const bool neg = scaled < sumTicks_;
  const std::uint64_t mag = wide::mulDivFloor(neg ? sumTicks_ - scaled : scaled - sumTicks_, fx::kOne, tRev);
  std::int64_t meas = neg ? -static_cast<std::int64_t>(mag) : static_cast<std::int64_t>(mag);
  // minus (i_c - mean i) = (2 i_c - (P - 1)) / 2 spacings
  meas -= (static_cast<std::int64_t>(2U * ic) - static_cast<std::int64_t>(p - 1U)) *
          static_cast<std::int64_t>(fx::kOne / 2U);
  // acceleration: + dT_rev * M2 / (2 P T_rev), M2 = mean (i - i_c)^2 = (P^2 + 2)/12 (even P),
  // (P^2 - 1)/12 (odd P)
  const std::uint64_t m2num = meanSquareTimes12(p);
  const std::uint64_t corr =
      wide::mulDivFloor(absDiffU(tRev, tRevPrev) * m2num, fx::kOne, std::uint64_t{24U} * p * tRev);
  meas += (tRev >= tRevPrev) ? static_cast<std::int64_t>(corr) : -static_cast<std::int64_t>(corr);
  // The correction assumes constant acceleration over the two revolutions; a change of
  // acceleration (the second difference of three revolution times) is what it cannot remove.
  const std::uint64_t d1 = tRev + tRevPrev2;
  const std::uint64_t d2 = 2U * tRevPrev;
  const std::uint64_t jerk = wide::mulDivCeil(absDiffU(d1, d2) * m2num, fx::kOne, std::uint64_t{24U} * p * tRev);
  if (corr / 2U + jerk > positions_->tolQ16()) {
    return;  // accelerating too hard (or too unevenly) for the correction to be trusted
  }
  if (dir_ == Rotation::Reverse) {
    meas = -meas;  // time runs against the pulse order
  }
  const std::uint64_t quant = (std::uint64_t{3U} * p * fx::kOne + tRev - 1U) / tRev;
  positions_->learn(PositionSample{c.pulse, meas, quant + corr / 2U + jerk + 2U});
}

void EdgeTrack::onTick(std::uint32_t tickTimerRaw) {
  const std::uint64_t t = clock_.extend(tickTimerRaw);
  Boundary b{true, t, false, EdgeRecord{0U, 0, 0U, 0U}, false, EdgeRecord{0U, 0, 0U, 0U}};
  const std::uint32_t skip = unconfirmed();  // a pending edge's number may still change
  if (recorded_ >= 1U + skip) {
    b.hasLast = true;
    b.last = history(skip);
    if (recorded_ >= 2U + skip && history(skip + 1U).direction == b.last.direction) {
      b.hasPrev = true;
      b.prev = history(skip + 1U);
    }
  }
  boundaries_[head_] = b;
  head_ = (head_ + 1U == kBoundaries) ? 0U : head_ + 1U;
  filled_ = filled_ < kBoundaries ? filled_ + 1U : filled_;
}

Boundary EdgeTrack::boundary(std::uint32_t age) const {
  if (age >= filled_) {
    return Boundary{false, 0U, false, EdgeRecord{0U, 0, 0U, 0U}, false, EdgeRecord{0U, 0, 0U, 0U}};
  }
  const std::uint32_t back = age + 1U;  // <= kBoundaries
  return boundaries_[head_ >= back ? head_ - back : head_ + kBoundaries - back];
}

bool EdgeTrack::edge(std::uint32_t age, EdgeRecord& out) const {
  if (age >= recorded_) {
    return false;
  }
  out = history(age);
  return true;
}

}  // namespace rwtacho::core
