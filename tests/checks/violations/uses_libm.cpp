// Violation: a libm call (double arithmetic and a hosted math library) in flight code.
#include <cmath>
#include <cstdint>

std::int32_t sineInMilli(std::int32_t milliRad);
std::int32_t sineInMilli(std::int32_t milliRad) {
  return static_cast<std::int32_t>(1000.0 * std::sin(static_cast<double>(milliRad) / 1000.0));
}
