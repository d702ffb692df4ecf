// Fixed-point quantities of the flight core. The format is part of each type's name.
//
// All flight-core arithmetic is integer. The two formats below carry 16 fractional bits; their
// worked examples are tests (tests/core/test_fixed_point.cpp).
//
//   RpmQ16   : signed Q15.16 wheel speed in rpm.  value = raw / 65536 rpm.
//              range -32768 .. +32767.99998 rpm, one LSB = 1/65536 rpm = 1.53e-5 rpm.
//              50 rpm            -> raw  3'276'800
//              33.333.. rpm      -> raw  2'184'533 (floor), reads back 33.333328 rpm
//              -0.5 rpm          -> raw    -32'768
//   CountQ16 : unsigned Q16.16 pulse count per sample (mcnt_exact of eq 9 when it is a speed).
//              value = raw / 65536 counts. range 0 .. 65535.99998 counts, LSB = 1.53e-5 counts.
//              1.5 counts        -> raw     98'304
//              the integer part is N = P*N1 + N2 (eq 1), the fraction is phi_rem / (360/P).
#pragma once

#include <cstdint>

namespace rwtacho::fx {

constexpr unsigned kFracBits = 16U;
constexpr std::uint32_t kOne = std::uint32_t{1} << kFracBits;  // 65536
constexpr std::uint32_t kFracMask = kOne - 1U;

struct RpmQ16 {
  std::int32_t raw;
  static constexpr RpmQ16 fromInt(std::int32_t rpm) {
    return RpmQ16{static_cast<std::int32_t>(static_cast<std::uint32_t>(rpm) << kFracBits)};
  }
  constexpr std::int32_t floorInt() const {
    return raw >> kFracBits;
  }  // arithmetic shift (C++20 defines it, GCC/Clang always did)
  friend constexpr bool operator==(RpmQ16 a, RpmQ16 b) { return a.raw == b.raw; }
  friend constexpr bool operator!=(RpmQ16 a, RpmQ16 b) { return a.raw != b.raw; }
};

struct CountQ16 {
  std::uint32_t raw;
  static constexpr CountQ16 fromInt(std::uint32_t counts) { return CountQ16{counts << kFracBits}; }
  constexpr std::uint32_t floorInt() const { return raw >> kFracBits; }
  constexpr std::uint32_t ceilInt() const { return (raw >> kFracBits) + (((raw & kFracMask) != 0U) ? 1U : 0U); }
  constexpr std::uint32_t frac() const { return raw & kFracMask; }
  friend constexpr bool operator==(CountQ16 a, CountQ16 b) { return a.raw == b.raw; }
  friend constexpr bool operator!=(CountQ16 a, CountQ16 b) { return a.raw != b.raw; }
};

constexpr std::int32_t kRpmQ16Max = INT32_MAX;

// Wrapping difference of a free-running counter of `widthBits` bits (1..32). Unsigned subtraction
// is defined modulo 2^32 in C++ (signed overflow is not), so the difference is taken unsigned and
// masked to the counter's width: 0xFE -> 0x03 on an 8-bit counter is 5 pulses.
constexpr std::uint32_t wrappingDelta(std::uint32_t now, std::uint32_t prev, unsigned widthBits) {
  const std::uint32_t mask = (widthBits >= 32U) ? std::uint32_t{0xFFFFFFFFU} : ((std::uint32_t{1} << widthBits) - 1U);
  return (now - prev) & mask;
}

}  // namespace rwtacho::fx
