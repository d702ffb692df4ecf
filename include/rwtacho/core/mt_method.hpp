// M/T method (the paper's secondary method on satellites): the angle between the last healthy
// edge before the window's start tick and the last one before its end tick, over the time
// between those two captured edges. Its error is not the one-count quantization of the
// M-method: only the misplacement of the two end pulses (e spacings, none when they are the
// same pulse a whole number of revolutions apart, and the learned bound when the pattern is
// calibrated) and one timer tick of capture quantization (interval_speed.hpp).
//
// With MtParams::accelQ16 = 0 the claim is about the measured span itself, [t_a, t_b]. With an
// acceleration bound a > 0 it is about the moving average's window, [tick n-W, tick n]: the span
// starts and ends up to one gap away from it, which under |dx/dt| <= a (counts per period per
// period) moves the mean by at most a * (|t_{n-W} - t_a| + |t_n - t_b|) / Ts; that allowance is
// added. With no edge inside the window (below one pulse per window) the last two
// edges are used (the T-method), and the allowance grows with their age.
#pragma once

#include <cstdint>

#include "rwtacho/core/edge_track.hpp"
#include "rwtacho/core/interval_speed.hpp"
#include "rwtacho/core/pulse_positions.hpp"
#include "rwtacho/core/speed_estimate.hpp"

namespace rwtacho::core {

struct MtParams {
  std::uint16_t windowSamples;  ///< W: boundaries back (1..calcfg::kMaxWindow)
  PeriodTicks period;           ///< Ts in timer ticks
  std::uint64_t accelQ16;       ///< 0: claim about the span; else the acceleration bound (Q16), claim about the window
};

/// Task context, O(1), right after EdgeTrack::onTick. `positions` null: the plain M/T method;
/// otherwise the learned offsets correct the two end pulses once both are converged.
SpeedEstimate mtEstimate(const EdgeTrack& track, const MtParams& p, const PulsePositions* positions);

/// Angle between two healthy edges of one direction epoch, Q16 spacings, and its misplacement
/// bound (shared with the T-method).
struct EdgeAngle {
  bool valid;
  std::uint64_t angleQ16;
  std::uint64_t errQ16;
};
EdgeAngle edgeAngle(const EdgeRecord& from, const EdgeRecord& to, std::uint32_t pulsesPerRev, std::uint64_t eQ16,
                    const PulsePositions* positions);

}  // namespace rwtacho::core
