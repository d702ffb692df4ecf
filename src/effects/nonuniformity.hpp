// The nonuniformity effect's pulse placement (nonuniformity.cpp): each pulse's offset from its
// brackets on its own (P free offsets), the engine's PulsePlacement for the effect.
#pragma once

#include <vector>

#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::effects {

/// One pulse's offset from its brackets: d <= every `up` value and d > every `dn` value.
/// Consistent brackets: the middle of the feasible interval and its uniform standard error; one
/// side only: the nominal 0 if allowed, else just inside; inconsistent: the least-squares
/// compromise, with the rms of its violations. `known` is false without brackets.
struct OffsetEstimate {
  bool known = false;
  double value = 0.0;
  double error = -1.0;
};
OffsetEstimate offsetFromBrackets(const std::vector<double>& up, const std::vector<double>& dn);

/// Every pulse on its own: offsetFromBrackets() per pulse.
class IntervalPlacement final : public PulsePlacement {
 public:
  void fitOffsets(const OffsetBrackets& b, std::vector<double>& offsets, std::vector<double>& errors) const override;
};

}  // namespace rwtacho::effects
