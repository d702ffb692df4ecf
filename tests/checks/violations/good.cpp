// Control case: follows every flight rule; every checker must accept it.
#include <array>
#include <cstdint>

namespace flight_check_control {
inline constexpr std::uint32_t kSlots = 8U;

template <std::uint32_t N>
std::uint32_t sumFirst(const std::array<std::uint32_t, N>& v) {
  std::uint32_t s = 0U;
  for (std::uint32_t i = 0U; i < N; ++i) {
    s += v[i];
  }
  return s;
}

std::uint32_t control(std::uint32_t x);
std::uint32_t control(std::uint32_t x) {
  std::array<std::uint32_t, kSlots> v{};
  for (std::uint32_t i = 0U; i < kSlots; ++i) {
    v[i] = x + i;
  }
  return sumFirst<kSlots>(v) / (x | 1U);
}
}  // namespace flight_check_control
