// Pulse health: is the interval between two captured edges one a healthy tacho can make?
//
// Consecutive healthy gaps g_k = 1 + d_{k+1} - d_k (spacings) lie in [1 - e, 1 + e], so the ratio
// of an interval to the previous healthy one lies in [(1-e)/(1+e), (1+e)/(1-e)], widened by a
// margin for acceleration and timer resolution: outside it the interval is structurally wrong.
// Once the pattern is learned the structural band is centred on the expected ratio
// g_k / g_{k-1}, and a second, tight band (the learned tolerance) flags a pulse that moved
// within theta_e (a shifted magnet, a replaced wheel): it is relearned, not renumbered.
//   * a dead pulse merges two gaps: ratio ~ 2 (n dead in a row: ~ n + 1)  -> Missing
//   * a doubled pulse or a chattering magnet splits a gap: ratio << 1     -> Spurious
// Both are offsets no misplacement within theta_e can make (e < 1/3 keeps them apart from the
// healthy band without learning; with learning any e < 1 does).
#pragma once

#include <cstdint>

namespace rwtacho::core {

enum class PulseFault : std::uint8_t {
  None,
  Missing,   ///< one or more pulses did not produce an edge (dead pulse)
  Spurious,  ///< an edge no pulse explains (doubled pulse, chattering magnet, noise)
  Moved,     ///< a healthy-looking interval that disagrees with the learned pattern
};

struct IntervalVerdict {
  PulseFault fault;
  std::uint32_t missing;  ///< pulses missing before this edge (Missing only)
};

/// Limits of the interval ratio, Q16 (1.0 = 65'536).
struct RatioLimits {
  std::uint64_t loQ16;
  std::uint64_t hiQ16;
};

/// The learned limits around the expected ratio r = g_k / g_{k-1}: r/(1+m) .. r(1+m).
RatioLimits learnedLimits(std::uint64_t expectedRatioQ16, std::uint64_t marginQ16);

/// The structural limits centred on an expected ratio r (1.0 unlearned, g_k / g_{k-1} learned):
/// r (1-e)/((1+e)(1+m)) .. r (1+e)(1+m)/(1-e). e, m in Q16 (e < 1).
RatioLimits structuralLimits(std::uint64_t expectedRatioQ16, std::uint64_t eQ16, std::uint64_t marginQ16);

/// Task context, O(1). `dtTicks` this interval, `prevTicks` the last healthy one (> 0).
/// Both intervals are taken as uncertain by one timer tick (a capture is floored to the tick):
/// a verdict needs every ratio they allow outside the limits. Outside `structural`: Missing or
/// Spurious. Inside it but outside `learned` (when given):
/// Moved. Otherwise None.
IntervalVerdict classifyInterval(std::uint64_t dtTicks, std::uint64_t prevTicks, RatioLimits structural,
                                 const RatioLimits* learned);

}  // namespace rwtacho::core
