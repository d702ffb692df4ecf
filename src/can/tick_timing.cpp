// The tick timing a CAN flight node measures (can/tick_timing.hpp).
#include "rwtacho/can/tick_timing.hpp"

namespace rwtacho::can {

std::uint64_t boundaryTimingUs(std::uint64_t nominalUs, std::uint64_t frameUs, std::uint32_t counterPeriodUs) {
  const std::uint64_t off = nominalUs > frameUs ? nominalUs - frameUs : frameUs - nominalUs;
  return off + counterPeriodUs;
}

void TickTimingStats::record(std::uint64_t us) {
  const std::uint64_t bin = us / 1000U;
  ++bins_[bin < bins_.size() ? bin : bins_.size() - 1U];
  ++count_;
  max_ = us > max_ ? us : max_;
}

std::uint64_t TickTimingStats::percentileUs(std::uint32_t permille) const {
  const std::uint64_t need = (std::uint64_t{count_} * permille + 999U) / 1000U;
  std::uint64_t seen = 0U;
  for (std::size_t i = 0U; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= need && seen > 0U) {
      return i + 1U == bins_.size() ? max_ : (i + 1U) * 1000U;
    }
  }
  return 0U;
}

}  // namespace rwtacho::can
