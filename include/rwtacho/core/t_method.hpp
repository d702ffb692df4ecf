// T-method: the speed from the time the last m healthy edges took. With m = P (one revolution)
// the angle is exactly 360 deg whatever the misplacement; with m = 1 (the classic T-method) it
// is one gap, 1 +- e spacings. Error bound: interval_speed.hpp (misplacement of the two end
// pulses, one timer tick of capture quantization). The claim is about the mean speed over the
// measured interval itself, [t of edge m back, t of the newest edge], which ends at the last
// edge, not at the tick: below a few pulses per period the T-method is older than the M-method.
#pragma once

#include <cstdint>

#include "rwtacho/core/edge_track.hpp"
#include "rwtacho/core/interval_speed.hpp"
#include "rwtacho/core/speed_estimate.hpp"

namespace rwtacho::core {

/// Task context, O(1). `edges` 1..calcfg::kEdgeHistory - 1.
SpeedEstimate tEstimate(const EdgeTrack& track, std::uint32_t edges, PeriodTicks period);

}  // namespace rwtacho::core
