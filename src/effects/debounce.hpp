// The debounce's input filter (debounce.cpp): which pulses a dead time after each accepted edge
// keeps along a trajectory, the engine's EdgeFilter for the debounce effect.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::effects {

class DeadTimeFilter final : public EdgeFilter {
 public:
  DeadTimeFilter() = default;
  /// An edge closer than deadTimeSec after the last accepted one is dropped; the last edge
  /// accepted before the log came leadSec before its first boundary.
  DeadTimeFilter(double deadTimeSec, double leadSec) : tau_(deadTimeSec), lead_(leadSec) {}
  bool accept(const EdgeFilterContext& ctx, std::vector<std::int64_t>& accepted, std::vector<std::int64_t>& before,
              std::int64_t& base) const override;
  /// Pulses whose time the last accept() compared with the dead time (its work; the fast path's
  /// samples, accepted whole, time none).
  std::size_t timed() const { return timed_; }

 private:
  /// The walk when the trajectory's spacing stays in one class of the dead time (debounce.cpp):
  /// after the first accepted pulse every m-th; false when it does not apply (nothing written).
  bool oneClassWalk(const EdgeFilterContext& c, double lastT, std::int64_t j, std::int64_t count,
                    std::vector<std::int64_t>& accepted, std::vector<std::int64_t>& before) const;

  double tau_ = 0.0;
  double lead_ = 0.0;
  mutable std::size_t timed_ = 0;
};

}  // namespace rwtacho::effects
