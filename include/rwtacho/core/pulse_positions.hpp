// The learned pulse pattern: each pulse's offset from the uniform grid, learned online from
// captured edge times, with the error bound the estimators may rely on.
//
// Self-calibration uses only the fact that the P gaps of a wheel close to exactly 360 deg: over
// the last P edges (each pulse once) at speed v, edge i is at time t_i with
//     P (t_c - mean t) / T_rev - (i_c - mean i) = d_c - mean d      (spacings, T_rev = t_j - t_{j-P}),
// for the edge c in the middle of the window, so no reference speed or index pulse is needed.
// Under constant acceleration the times are quadratic in angle; the middle edge's bias is
// (kappa/2) mean((i - i_c)^2), kappa = -dT_rev / (P T_rev) from two consecutive revolution times,
// and is removed; the same expression of the second difference of three revolution times (a
// change of acceleration) bounds what is left, and an edge is not learned from when half the
// correction plus that bound exceeds the tolerance.
// In reverse rotation the same holds with time running against the pulse order (sign flips).
//
// Each measurement's error bound is the timer quantization (3 P / T_rev spacings, one tick on
// t_c, on the mean and on T_rev) plus half the acceleration correction. A pulse's learned offset
// is an exponential average (weight 2^-calcfg::kLearnShift); it is trusted ("converged") after
// calcfg::kConvergedUpdates measurements that all agreed with it within tol + their bounds. A
// measurement that disagrees by more restarts that pulse (a moved magnet, a replaced wheel):
// its offset is taken from the new measurement and it is untrusted again. Its error bound:
//     |learned_k - (d_k - mean d)| <= tol + max measurement bound        (positionErrQ16)
// where tol is the configured pattern tolerance (speed ripple and edge jitter the timer cannot
// see); the tests check it on exact edge streams.
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/core/calibration_config.hpp"

namespace rwtacho::core {

/// One measurement of the middle edge of a revolution window (edge_track.hpp computes it).
struct PositionSample {
  std::uint16_t pulse;     ///< pulse index (0..P-1) of the middle edge
  std::int64_t offsetQ16;  ///< measured d_c - mean d, Q16 spacings (accel-corrected)
  std::uint64_t errQ16;    ///< bound of this measurement's error, Q16 spacings
};

class PulsePositions {
 public:
  /// Task context. tolQ16: the pattern tolerance (Q16 spacings).
  void configure(std::uint32_t pulsesPerRev, std::uint64_t tolQ16);
  /// Forget everything (a new wheel, a new configuration).
  void reset();
  /// Task context, O(1).
  void learn(const PositionSample& s);
  /// Task context, O(1): pulse `pulse` no longer matches (pulse health saw it move); it is
  /// untrusted until relearned.
  void forget(std::uint32_t pulse);

  bool converged(std::uint32_t pulse) const { return pulse < pulses_ && updates_[pulse] >= calcfg::kConvergedUpdates; }
  /// Converged and confirmed by a measurement since the last suspectAll(): only a trusted
  /// position may narrow an estimate's claim.
  bool trusted(std::uint32_t pulse) const { return converged(pulse) && verified_[pulse] == epoch_; }
  /// Task context, O(1): the task lost sight of the wheel (a gap it could not time): the wheel
  /// may have been replaced meanwhile. Every position stays learned (for the health limits) but
  /// untrusted until a new measurement agrees with it (or relearns it).
  void suspectAll();
  /// Every pulse converged.
  bool allConverged() const { return convergedPulses_ == pulses_ && pulses_ > 0U; }
  std::int32_t offsetQ16(std::uint32_t pulse) const { return pulse < pulses_ ? offset_[pulse] : 0; }
  /// |learned - true| bound of a converged pulse, Q16 spacings.
  std::uint64_t positionErrQ16(std::uint32_t pulse) const {
    return pulse < pulses_ ? tolQ16_ + errQ16_[pulse] : UINT64_MAX;
  }
  std::uint32_t pulses() const { return pulses_; }
  std::uint32_t convergedPulses() const { return convergedPulses_; }
  /// Measurements that disagreed with a converged pulse (pattern changes), wrapping.
  std::uint32_t restarts() const { return restarts_; }
  std::uint64_t tolQ16() const { return tolQ16_; }

 private:
  std::array<std::int32_t, calcfg::kMaxPulses> offset_{};
  std::array<std::uint32_t, calcfg::kMaxPulses> errQ16_{};
  std::array<std::uint8_t, calcfg::kMaxPulses> updates_{};
  std::array<std::uint16_t, calcfg::kMaxPulses> verified_{};  // epoch of the last agreeing measurement
  std::uint16_t epoch_ = 0U;
  std::uint32_t pulses_ = 0U;
  std::uint32_t convergedPulses_ = 0U;
  std::uint32_t restarts_ = 0U;
  std::uint64_t tolQ16_ = 0U;
};

}  // namespace rwtacho::core
