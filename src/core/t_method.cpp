// T-method (include/rwtacho/core/t_method.hpp).
#include "rwtacho/core/t_method.hpp"

#include "rwtacho/core/mt_method.hpp"

namespace rwtacho::core {

SpeedEstimate tEstimate(const EdgeTrack& track, std::uint32_t edges, PeriodTicks period) {
  EdgeRecord b{};
  EdgeRecord a{};
  const std::uint32_t skip = track.unconfirmed();  // a pending edge's number may still change
  if (edges < 1U || !track.edge(skip, b) || !track.edge(edges + skip, a)) {
    return kNoEstimate;
  }
  const EdgeAngle ang = edgeAngle(a, b, track.pulsesPerRev(), track.eQ16(), nullptr);
  if (!ang.valid) {
    return kNoEstimate;
  }
  const IntervalSpeed s = intervalSpeed(ang.angleQ16, ang.errQ16, b.timeTicks - a.timeTicks, period);
  if (!s.valid) {
    return kNoEstimate;
  }
  return SpeedEstimate{true, s.xQ16, s.uQ16, a.timeTicks, b.timeTicks, ang.errQ16};
}

}  // namespace rwtacho::core
