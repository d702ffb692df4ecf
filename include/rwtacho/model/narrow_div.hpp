// Unsigned 64-bit division that takes the 32-bit divide when both operands fit in 32 bits.
//
// On the 32-bit targets a 64-bit `/` is a call to libgcc's __aeabi_uldivmod (about 50
// instructions on the Cortex-M4F, several hundred on the Cortex-M0), while a 32-bit one is a
// single UDIV on ARMv7-M (__aeabi_uidiv on ARMv6-M). Most of the flight core's divisions have
// small operands at run time (a window's sum of counts in Q16, a few periods), so testing the
// high words first keeps the exact 64-bit result and spends the long division only when it is
// needed. The result is n / d, bit for bit, for every input (tests/core/test_narrow_div.cpp).
//
// Worked example: divU64(3 << 16, 18) = 10'922 (a 32-bit divide); divU64(1 << 40, 3) =
// 366'503'875'925 (the 64-bit one).
#pragma once

#include <cstdint>

namespace rwtacho::fx {

/// n / d (d > 0), exactly as the 64-bit division.
constexpr std::uint64_t divU64(std::uint64_t n, std::uint64_t d) {
  if (((n | d) >> 32U) == 0U) {
    return static_cast<std::uint32_t>(n) / static_cast<std::uint32_t>(d);
  }
  return n / d;
}

}  // namespace rwtacho::fx
