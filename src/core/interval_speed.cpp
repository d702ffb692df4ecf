// Speed and bound from an angle over a time interval (include/rwtacho/core/interval_speed.hpp).
#include "rwtacho/core/interval_speed.hpp"

#include "rwtacho/core/calibration_config.hpp"
#include "rwtacho/core/wide_math.hpp"
#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

namespace {
// Angles above 2^44 Q16 spacings (2^28 pulses) are beyond any window the core accepts.
constexpr std::uint64_t kMaxAngleQ16 = std::uint64_t{1} << 44;
static_assert(calcfg::kMaxIntervalTicks * PeriodTicks::kDen < (std::uint64_t{1} << 62), "denominator overflows");
}  // namespace

IntervalSpeed intervalSpeed(std::uint64_t angleQ16, std::uint64_t angleErrQ16, std::uint64_t ticks,
                            PeriodTicks period) {
  if (ticks < 2U || ticks > calcfg::kMaxIntervalTicks || angleQ16 > kMaxAngleQ16 || period.num == 0U) {
    return IntervalSpeed{false, 0U, 0U};
  }
  const std::uint64_t err = angleErrQ16 > kMaxAngleQ16 ? kMaxAngleQ16 : angleErrQ16;
  const std::uint64_t x = wide::mulDivFloor(angleQ16, period.num, ticks * PeriodTicks::kDen);
  const std::uint64_t hi = wide::mulDivCeil(angleQ16 + err, period.num, (ticks - 1U) * PeriodTicks::kDen);
  const std::uint64_t lo =
      angleQ16 > err ? wide::mulDivFloor(angleQ16 - err, period.num, (ticks + 1U) * PeriodTicks::kDen) : 0U;
  if (x == UINT64_MAX || hi == UINT64_MAX) {
    return IntervalSpeed{false, 0U, 0U};
  }
  const std::uint64_t up = hi - x;
  const std::uint64_t down = x - lo;
  return IntervalSpeed{true, x, (up > down ? up : down) + 1U};
}

}  // namespace rwtacho::core
