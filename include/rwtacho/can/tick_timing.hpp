// The tick timing a CAN flight node measures: how far a sample boundary (the instant of the
// counter total the sampling tick latched) is from the tick's nominal instant, and the
// distribution of it over a run. No heap, no floating point.
#pragma once

#include <array>
#include <cstdint>

namespace rwtacho::can {

/// The boundary's timing: the latched total is the one of the wheel frame received (kernel
/// receive time) at `frameUs`, so the boundary sits |nominalUs - frameUs| from its nominal instant,
/// plus up to one counter period (the wheel reads its counter before the frame is on the bus).
/// When the tick itself runs doesn't matter unless frames arrived after the nominal instant:
/// they are then the latched ones, and `frameUs` says so.
std::uint64_t boundaryTimingUs(std::uint64_t nominalUs, std::uint64_t frameUs, std::uint32_t counterPeriodUs);

/// The boundary's signed offset, us: `frameUs - nominalUs` (negative: the latched total was read
/// before the nominal instant), saturated to TEL_TIMING.boundary_offset's +-2^23 us.
std::int32_t boundaryOffsetUs(std::uint64_t nominalUs, std::uint64_t frameUs);

/// The timings of a run in 1 ms bins (the last: 255 ms and more) and the largest.
class TickTimingStats {
 public:
  void record(std::uint64_t us);
  std::uint32_t count() const { return count_; }
  std::uint64_t maxUs() const { return max_; }
  /// The upper edge (us) of the smallest bin that holds at least `permille`/1000 of the timings;
  /// the largest timing when that is the last bin; 0 before any.
  std::uint64_t percentileUs(std::uint32_t permille) const;

 private:
  std::array<std::uint32_t, 256> bins_{};
  std::uint32_t count_ = 0U;
  std::uint64_t max_ = 0U;
};

}  // namespace rwtacho::can
