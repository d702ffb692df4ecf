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

/// The ratio of an interval to the last healthy one, Q16, and the range of ratios the timer
/// tick allows (each capture is floored to the tick: both intervals are uncertain by one tick).
struct IntervalRatio {
  bool known;               ///< false without a previous interval (prevTicks == 0)
  std::uint64_t dtTicks;    ///< the interval
  std::uint64_t prevTicks;  ///< the last healthy one
  std::uint64_t lo;         ///< floor((dt - 1) / (prev + 1)), Q16; 0 for dt <= 1
  std::uint64_t hi;         ///< ceil((dt + 1) / (prev - 1)), Q16; prev - 1 taken as 1 for prev <= 1
};

/// Task context, O(1). `dtTicks` this interval, `prevTicks` the last healthy one (0: none).
IntervalRatio intervalRatio(std::uint64_t dtTicks, std::uint64_t prevTicks);

/// Task context, O(1), no division: a verdict needs every ratio `r` allows outside the limits.
/// Outside `structural`: Missing or Spurious. Inside it but outside `learned` (when given):
/// Moved. Otherwise None (also when the ratio is not known).
IntervalVerdict classifyRatio(const IntervalRatio& r, RatioLimits structural, const RatioLimits* learned);

/// classifyRatio(intervalRatio(dtTicks, prevTicks), structural, learned).
IntervalVerdict classifyInterval(std::uint64_t dtTicks, std::uint64_t prevTicks, RatioLimits structural,
                                 const RatioLimits* learned);

}  // namespace rwtacho::core
