// The task side of the captured-edge stream: every edge's time (extended to 64 bits), which
// pulse it was (tracked mod P, through dropped timestamps, dead pulses, spurious edges and
// direction changes), the pulse-health verdict of each interval, the edge history the pattern
// learner measures from, and one boundary record per sampling tick (the last healthy edge
// before the tick) for the T, M/T and calibrated estimators.
//
//   EdgeRing (ISR) --> EdgeTrack::onEdge (task, in order) --> PulsePositions::learn (if allowed)
//   sampling tick  --> EdgeTrack::onTick(timer value latched at the tick)
//
// Pulse numbering: the wheel angle is in the gap above pulse `gap`. Forward, an edge crosses
// pulse gap + 1 and the angle is then above it; in reverse an edge crosses pulse `gap` and the
// angle is then above gap - 1 (the same convention as the count-log: a pulse belongs to the
// sample in which the wheel crosses it, in either direction). Rotation must not reverse
// between two edges without the task knowing (the direction is given per sample).
//
// The health margins include what the configured acceleration can do to the ratio of two
// consecutive intervals (5/4 a dt^2 / spacing): a healthy wheel is never flagged. At low speed
// that allowance grows as 1/v^2 and one interval against the previous one no longer tells a
// dead pulse from a slow-down the acceleration bound allows. An interval long enough to be a
// dead pulse at constant speed (but not beyond what the acceleration allows) is therefore held
// as "pending" and judged again when the next edge arrives, against both neighbours: a healthy
// wheel that covers one gap that slowly must slow down and speed up again within it, which
// needs a >= (v - v_mid) / T per gap (deadPulseAgainstBothNeighbours). Until then the pending
// edge is not used as a boundary, not learned from, and not used by the T-method; a confirmed
// dead pulse renumbers it. This halves the speed below which a dead pulse is ambiguous
// (docs/accuracy.md: a v^2 < 60 alpha / P rpm^2 region remains where no timing check can tell).
// A speed change faster than that bound is not a healthy wheel and may be flagged.
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/core/calibration_config.hpp"
#include "rwtacho/core/capture_clock.hpp"
#include "rwtacho/core/edge_ring.hpp"
#include "rwtacho/core/pulse_health.hpp"
#include "rwtacho/core/pulse_positions.hpp"

namespace rwtacho::core {

enum class Rotation : std::uint8_t { Forward, Reverse };

struct EdgeTrackConfig {
  std::uint32_t pulsesPerRev;      ///< P
  std::uint8_t timerBits;          ///< capture timer width, 16..32
  std::uint64_t eQ16;              ///< misplacement e = 2 theta_e P / 360, Q16 spacings
  std::uint64_t healthMarginQ16;   ///< ratio margin before the pattern is learned (accel, timer)
  std::uint64_t learnedMarginQ16;  ///< ratio margin once the neighbouring pulses are learned
  std::uint64_t accelQ16;          ///< largest change of counts per period, per period, Q16
  std::uint64_t periodTicksNum;    ///< Ts in timer ticks times 1e6 (PeriodTicks::num)
};

/// One healthy edge.
struct EdgeRecord {
  std::uint64_t timeTicks;  ///< extended capture time
  std::int32_t pulseNo;     ///< unwrapped pulse number (differences are pulses passed)
  std::uint16_t pulse;      ///< pulse index 0..P-1
  std::uint16_t direction;  ///< direction epoch: changes at every reversal
};

/// What the estimators know at a sampling tick.
struct Boundary {
  bool valid;               ///< a tick was recorded here
  std::uint64_t tickTicks;  ///< extended time of the tick
  bool hasLast;
  EdgeRecord last;  ///< last healthy edge at or before the tick
  bool hasPrev;
  EdgeRecord prev;  ///< the healthy edge before `last` (same direction epoch)
};

struct PulseHealthStatus {
  std::uint32_t missingPulses;   ///< total pulses flagged dead (wrapping)
  std::uint32_t spuriousEdges;   ///< total edges flagged spurious
  std::uint32_t droppedEdges;    ///< total edges whose timestamp the ring dropped
  std::uint32_t movedPulses;     ///< intervals that disagreed with the learned pattern (relearned)
  PulseFault lastFault;          ///< kind of the last fault
  std::uint16_t lastFaultPulse;  ///< pulse index of the last fault
  std::uint32_t lastFaultEdge;   ///< edge sequence number of the last fault
  std::uint32_t faults;          ///< Missing + Spurious events (wrapping): changes when one is flagged
  std::uint32_t firstFaultEdge;  ///< edge sequence number of the first fault since configure
};

class EdgeTrack {
 public:
  /// Task context. `positions` (may be null) is used for the learned health limits and is
  /// taught when learning is allowed.
  void configure(const EdgeTrackConfig& c, PulsePositions* positions);
  /// Forget everything, pulse numbering included (a new configuration).
  void reset();
  /// A resync of the task (a gap longer than a timer wrap may have passed): the time chain and
  /// the boundaries restart; the pulse numbering does not, because the edges' sequence numbers
  /// (the wrapping edge total) say exactly how many pulses passed meanwhile, so the learned
  /// pattern stays aligned.
  void resync();

  /// Task context: direction of the edges that follow, and whether they may train the pattern.
  void beginSample(Rotation dir, bool learn) {
    dir_ = dir;
    learn_ = learn;
  }
  /// Task context, O(1), edges in order of their sequence numbers.
  void onEdge(const CapturedEdge& e);
  /// Task context, O(1): the sampling tick (timer value latched at the tick).
  void onTick(std::uint32_t tickTimerRaw);

  /// Boundary `age` ticks ago (0 = the last tick); invalid beyond calcfg::kMaxWindow.
  Boundary boundary(std::uint32_t age) const;
  /// The healthy edge `age` edges ago (0 = the newest); false beyond the history or before
  /// the first edge.
  bool edge(std::uint32_t age, EdgeRecord& out) const;
  /// Newest edges whose interval is still being judged (0 or 1): skip them (T-method).
  std::uint32_t unconfirmed() const { return pending_ ? 1U : 0U; }
  const PulseHealthStatus& health() const { return health_; }
  std::uint32_t pulsesPerRev() const { return cfg_.pulsesPerRev; }
  std::uint64_t eQ16() const { return cfg_.eQ16; }
  std::uint64_t now() const { return clock_.now(); }

 private:
  void record(std::uint64_t t, bool singleGap);
  void advance(std::uint32_t pulses);
  void measure();
  const EdgeRecord& history(std::uint32_t age) const {
    return history_[(serial_ - 1U - age) & (calcfg::kEdgeHistory - 1U)];
  }
  /// Structural limits, and the learned ones in `*learned` when not null (false: not learned).
  /// `expectedQ16`: the ratio the limits are centred on (1.0 where not learned).
  bool limitsFor(std::uint16_t lastPulse, std::uint64_t accelMarginQ16, RatioLimits& structural, RatioLimits* learned,
                 std::uint64_t& expectedQ16) const;
  /// A lower bound of the acceleration-free limits' upper end (limitsFor with margin 0), without
  /// a division: an interval ratio at or below it cannot be Missing against them.
  std::uint64_t stillHiFloor(std::uint64_t expectedQ16) const;
  std::uint64_t accelMarginQ16(std::uint64_t gapTicks) const;
  /// Bounds of the gap from `from` to its neighbour in the current direction, Q16 spacings.
  void gapBounds(std::uint16_t from, std::uint64_t& lo, std::uint64_t& hi) const;
  /// The pending interval tm (after t1, before t3) cannot be one gap of a healthy wheel.
  bool deadPulseAgainstBothNeighbours(std::uint64_t t1, std::uint64_t tm, std::uint64_t t3) const;
  void confirmPendingMissing();

  EdgeTrackConfig cfg_{18U, 32U, 0U, 0U, 0U, 0U, 1U};
  PulsePositions* positions_ = nullptr;
  CaptureClock clock_;
  Rotation dir_ = Rotation::Forward;
  bool learn_ = false;
  bool seqPrimed_ = false;
  std::uint32_t expectedSeq_ = 0U;
  // pulse state
  std::int32_t gapNo_ = 0;
  std::uint16_t gapPulse_ = 0U;
  std::uint16_t epoch_ = 0U;
  bool haveDir_ = false;
  Rotation lastDir_ = Rotation::Forward;
  // healthy edges
  std::array<EdgeRecord, calcfg::kEdgeHistory> history_{};
  std::uint32_t serial_ = 0U;        // healthy edges recorded (wrapping)
  std::uint32_t recorded_ = 0U;      // the same, saturating at the history's capacity
  std::uint32_t run_ = 0U;           // consecutive healthy single-gap edges, same direction
  std::uint64_t prevGapTicks_ = 0U;  // last healthy single-gap interval
  std::uint64_t base_ = 0U;          // origin of sumTicks_
  std::uint64_t sumTicks_ = 0U;      // sum of (t - base_) over the last min(run_, P) edges
  // the newest edge's interval, long enough to be a dead pulse, judged at the next edge
  bool pending_ = false;
  std::uint64_t pendingPrevGap_ = 0U;  // the healthy gap before it
  std::uint32_t pendingSeq_ = 0U;
  // boundaries
  std::array<Boundary, calcfg::kMaxWindow + 1U> boundaries_{};
  std::uint32_t head_ = 0U;    // next boundary slot
  std::uint32_t filled_ = 0U;  // boundaries recorded, saturating at the capacity
  PulseHealthStatus health_{0U, 0U, 0U, 0U, PulseFault::None, 0U, 0U, 0U, 0U};
};

}  // namespace rwtacho::core
