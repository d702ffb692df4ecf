// The tick timing a CAN flight node measures (can/tick_timing.hpp).
#include "rwtacho/can/tick_timing.hpp"

namespace rwtacho::can {

std::uint64_t boundaryTimingUs(std::uint64_t nominalUs, std::uint64_t frameUs, std::uint32_t counterPeriodUs) {
  const std::uint64_t off = nominalUs > frameUs ? nominalUs - frameUs : frameUs - nominalUs;
  return off + counterPeriodUs;
}

std::int32_t boundaryOffsetUs(std::uint64_t nominalUs, std::uint64_t frameUs) {
  constexpr std::uint64_t kMax = (1U << 23U) - 1U;
  if (frameUs >= nominalUs) {
    const std::uint64_t d = frameUs - nominalUs;
    return static_cast<std::int32_t>(d > kMax ? kMax : d);
  }
  const std::uint64_t d = nominalUs - frameUs;
  return -static_cast<std::int32_t>(d > kMax + 1U ? kMax + 1U : d);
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
