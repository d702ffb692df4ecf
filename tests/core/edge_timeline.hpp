// Exact edge timelines for the flight-core tests, computed here from first principles (not by
// the project's model or simulator): pulse k of P sits at k * 360/P + d_k (integer nanodegrees),
// the wheel angle is integrated microsecond-exactly with a rate that is constant within each
// sampling period (in 1/256 ndeg per us), and the counter at any instant is the number of pulse
// positions the angle has passed. The sampling tick can latch the counter late (tick-ISR latency),
// and pulses can be killed (dead teeth) to build faults.
#pragma once

#include <algorithm>
#include <cstdint>

namespace rwtacho::testing {

class EdgeTimeline {
 public:
  static constexpr std::uint32_t kMaxPulses = 256U;
  static constexpr std::int64_t kRevNdeg = 360'000'000'000LL;
  static constexpr std::int64_t kQ = 256;  // angle and rate sub-units per ndeg
  static constexpr std::int64_t kRevQ = kRevNdeg * kQ;

  /// rpm -> rate in 1/256 ndeg per microsecond (1 rpm = 6 deg/s = 6000 ndeg/us).
  static constexpr std::int64_t rateOfRpm(std::int64_t rpm) { return rpm * 6000 * kQ; }
  /// Largest rate change per period that stays within `rpmPerSec`: floor(alpha Ts 6 kQ).
  static constexpr std::int64_t rateStepOf(std::int64_t rpmPerSec, std::int64_t tsUs) {
    return rpmPerSec * tsUs * 6000 * kQ / 1'000'000;
  }

  /// `offsetsNdeg[k]` moves pulse k from k * 360/P (rounded down to the ndeg); |d_k| < 360 deg.
  EdgeTimeline(std::uint32_t pulsesPerRev, const std::int64_t* offsetsNdeg, std::int64_t startNdeg, std::int64_t rateQ)
      : pulses_(pulsesPerRev), rate_(rateQ) {
    for (std::uint32_t k = 0U; k < pulses_; ++k) {
      std::int64_t pos =
          static_cast<std::int64_t>(k) * kRevNdeg / pulses_ + (offsetsNdeg == nullptr ? 0 : offsetsNdeg[k]);
      pos %= kRevNdeg;
      pos += pos < 0 ? kRevNdeg : 0;
      pos_[k] = pos;
      alive_[k] = true;
    }
    rebuild();
    std::int64_t s = startNdeg % kRevNdeg;
    s += s < 0 ? kRevNdeg : 0;
    remQ_ = s * kQ;
  }

  /// Pulse k stops producing edges (a dead tooth or a broken sensor element).
  void kill(std::uint32_t k) {
    alive_[k] = false;
    rebuild();
  }

  std::int64_t rate() const { return rate_; }
  void setRate(std::int64_t rateQ) { rate_ = rateQ < 0 ? 0 : rateQ; }

  /// Edges of every pulse (healthy) and of the live pulses only, passed since angle 0 of
  /// revolution 0, at `afterUs` microseconds from now (the current period's rate).
  std::int64_t edgesAt(std::int64_t afterUs) const { return countAt(afterUs, sorted_, pulses_); }
  std::int64_t liveEdgesAt(std::int64_t afterUs) const { return countAt(afterUs, sortedAlive_, alivePulses_); }

  /// Moves time forward by `us` at the current rate.
  void advance(std::int64_t us) {
    const std::int64_t a = remQ_ + rate_ * us;
    revs_ += a / kRevQ;
    remQ_ = a % kRevQ;
  }

 private:
  void rebuild() {
    alivePulses_ = 0U;
    for (std::uint32_t k = 0U; k < pulses_; ++k) {
      sorted_[k] = pos_[k];
      if (alive_[k]) {
        sortedAlive_[alivePulses_++] = pos_[k];
      }
    }
    std::sort(sorted_, sorted_ + pulses_);
    std::sort(sortedAlive_, sortedAlive_ + alivePulses_);
  }
  std::int64_t countAt(std::int64_t afterUs, const std::int64_t* sorted, std::uint32_t n) const {
    const std::int64_t a = remQ_ + rate_ * afterUs;
    const std::int64_t revs = revs_ + a / kRevQ;
    const std::int64_t remNdeg = (a % kRevQ) / kQ;  // floor: a pulse at p is passed once the angle >= p
    const std::int64_t passed = std::upper_bound(sorted, sorted + n, remNdeg) - sorted;
    return revs * static_cast<std::int64_t>(n) + passed;
  }

  std::uint32_t pulses_;
  std::uint32_t alivePulses_ = 0U;
  std::int64_t pos_[kMaxPulses] = {};
  bool alive_[kMaxPulses] = {};
  std::int64_t sorted_[kMaxPulses] = {};
  std::int64_t sortedAlive_[kMaxPulses] = {};
  std::int64_t revs_ = 0;
  std::int64_t remQ_ = 0;
  std::int64_t rate_;
};

/// Pulses misplaced by +theta, -theta, +theta, ... (the review's alternating pattern).
inline void alternatingOffsets(std::uint32_t pulsesPerRev, std::int64_t thetaNdeg, std::int64_t* out) {
  for (std::uint32_t k = 0U; k < pulsesPerRev; ++k) {
    out[k] = (k % 2U == 0U) ? thetaNdeg : -thetaNdeg;
  }
}

}  // namespace rwtacho::testing
