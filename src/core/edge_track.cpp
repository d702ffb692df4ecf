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
  const std::uint64_t sq = (periodsQ16 * periodsQ16 + kOne - 1U) >> fx::kFracBits;  // Q16, <= 2^24
  const std::uint64_t m = wide::mulDivCeil(5U * cfg_.accelQ16, sq, 4U * kOne);
  return m > 4U * kOne ? 4U * kOne : m;
}

bool EdgeTrack::limitsFor(std::uint16_t lastPulse, std::uint64_t accelMargin, RatioLimits& structural,
                          RatioLimits& learned) const {
  const std::uint32_t p = cfg_.pulsesPerRev;
  const std::uint32_t l = lastPulse;
  const std::uint32_t lm = (l + p - 1U) % p;
  const std::uint32_t lp = (l + 1U) % p;
  structural = structuralLimits(fx::kOne, cfg_.eQ16, cfg_.healthMarginQ16 + accelMargin);
  if (positions_ == nullptr || p < 3U || !positions_->converged(l) || !positions_->converged(lm) ||
      !positions_->converged(lp)) {
    return false;
  }
  const std::int64_t one = fx::kOne;
  const std::int64_t below = one + positions_->offsetQ16(l) - positions_->offsetQ16(lm);  // gap lm -> l
  const std::int64_t above = one + positions_->offsetQ16(lp) - positions_->offsetQ16(l);  // gap l -> lp
  const std::int64_t prev = dir_ == Rotation::Forward ? below : above;
  const std::int64_t cur = dir_ == Rotation::Forward ? above : below;
  if (prev <= 0 || cur <= 0) {
    return false;
  }
  std::uint64_t err = positions_->positionErrQ16(l);
  const std::uint64_t em = positions_->positionErrQ16(lm);
  const std::uint64_t ep = positions_->positionErrQ16(lp);
  err = em > err ? em : err;
  err = ep > err ? ep : err;
  const std::uint64_t ratio =
      wide::mulDivFloor(static_cast<std::uint64_t>(cur), fx::kOne, static_cast<std::uint64_t>(prev));
  structural = structuralLimits(ratio, cfg_.eQ16, cfg_.healthMarginQ16 + accelMargin);
  // With the gaps known, a missing pulse adds a whole gap and a spurious edge removes at least
  // part of one: halfway (x1.5, x0.5 of the expected ratio, widened by the acceleration) tells
  // them apart whatever e is, where the e-centred band alone no longer can (low speed, large e).
  const RatioLimits halfway = learnedLimits(ratio, fx::kOne / 2U + accelMargin);
  const std::uint64_t halfLo = wide::mulDivFloor(ratio, fx::kOne, 2U * (fx::kOne + accelMargin));
  structural.hiQ16 = halfway.hiQ16 < structural.hiQ16 ? halfway.hiQ16 : structural.hiQ16;
  structural.loQ16 = halfLo > structural.loQ16 ? halfLo : structural.loQ16;
  learned = learnedLimits(ratio, cfg_.learnedMarginQ16 + accelMargin + 4U * err);
  return true;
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
  haveDir_ = true;
  lastDir_ = dir_;

  bool singleGap = run_ >= 1U;
  if (run_ >= 1U) {
    const EdgeRecord& last = history(0U);
    const std::uint64_t dt = t - last.timeTicks;
    if (prevGapTicks_ != 0U) {
      RatioLimits structural{0U, 0U};
      RatioLimits learned{0U, 0U};
      const bool isLearned = limitsFor(last.pulse, accelMarginQ16(prevGapTicks_), structural, learned);
      const IntervalVerdict v = classifyInterval(dt, prevGapTicks_, structural, isLearned ? &learned : nullptr);
      if (v.fault == PulseFault::Moved) {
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
      prevGapTicks_ = dt;
    }
  }
  record(t, singleGap);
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
  if (learn_ && positions_ != nullptr && run_ >= 3U * p + 1U) {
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
  if (recorded_ >= 1U) {
    b.hasLast = true;
    b.last = history(0U);
    if (recorded_ >= 2U && history(1U).direction == b.last.direction) {
      b.hasPrev = true;
      b.prev = history(1U);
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
