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

/// The most edges a dead time of tauSec accepts in a sample from t0Sec to t1Sec along any trajectory:
/// the accepted edges lie at least tau apart in [t0, t1], so at most floor((t1 - t0) / tau) + 1; the
/// times widened by a margin far above their rounding (INT64_MAX: no bound, tau not above it).
std::int64_t deadTimeMostAccepted(double t0Sec, double t1Sec, double tauSec);

/// An upper bound on the log-likelihood of the context's terms, over every trajectory the filter walks,
/// when the model's edge filter is a dead time of tauSec (FitContext::logLikelihoodBoundForAccepted
/// with deadTimeMostAccepted()); +infinity when the context has none.
double deadTimeLikelihoodBound(FitContext& ctx, double tauSec);

/// The debounce's fit of its dead time, since the program started (for tests): the classes of a dead
/// time (k - 1 to k pulse spacings) fitted from a cold start, and those not started because their
/// bound (deadTimeLikelihoodBound()) lies below the best class's likelihood.
std::size_t debounceClassColdStarts();
std::size_t debounceClassesRuledOut();
/// Whether the fit compares each class's bound before its cold start (default on; off: every class
/// started, as before, for the tests that check the bound changes nothing).
void setDebounceClassBound(bool on);

}  // namespace rwtacho::effects
