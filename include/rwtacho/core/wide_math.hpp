// a * b / d with a 128-bit intermediate, in portable 64-bit integer code: the M/T and T
// methods multiply an angle (Q16 spacings, up to 2^40) by a period in timer ticks (up to 2^30),
// which does not fit in 64 bits. No __int128 (absent on 32-bit targets): when the product fits
// in 64 bits (the common case) one 64-bit division (the same libgcc helper the core already
// uses on 32-bit targets), otherwise a shift-subtract division with a fixed 64-step loop.
//
// Worked example: mulDivFloor(1 << 16, 10'000, 30'000) = 21'845 (one count in Q16 is 65'536,
// 65'536 / 3 = 21'845.33, floor); mulDivCeil of the same is 21'846.
#pragma once

#include <cstdint>

namespace rwtacho::core::wide {

inline constexpr std::uint32_t kWordBits = 64U;

struct U128 {
  std::uint64_t hi;
  std::uint64_t lo;
};

/// Full 64 x 64 -> 128-bit product from four 32 x 32 -> 64-bit products.
constexpr U128 mul(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t aLo = a & 0xFFFFFFFFULL;
  const std::uint64_t aHi = a >> 32U;
  const std::uint64_t bLo = b & 0xFFFFFFFFULL;
  const std::uint64_t bHi = b >> 32U;
  const std::uint64_t ll = aLo * bLo;
  const std::uint64_t lh = aLo * bHi;
  const std::uint64_t hl = aHi * bLo;
  const std::uint64_t hh = aHi * bHi;
  const std::uint64_t mid = (ll >> 32U) + (lh & 0xFFFFFFFFULL) + (hl & 0xFFFFFFFFULL);  // < 3 * 2^32
  const std::uint64_t lo = (mid << 32U) | (ll & 0xFFFFFFFFULL);
  const std::uint64_t hi = hh + (lh >> 32U) + (hl >> 32U) + (mid >> 32U);
  return U128{hi, lo};
}

/// Quotient and remainder of n / d (d > 0). The quotient saturates at UINT64_MAX when it does
/// not fit in 64 bits (n.hi >= d); the remainder is then meaningless.
struct DivResult {
  std::uint64_t q;
  std::uint64_t r;
  bool saturated;
};
constexpr DivResult div(U128 n, std::uint64_t d) {
  if (d == 0U || n.hi >= d) {
    return DivResult{UINT64_MAX, 0U, true};
  }
  if (n.hi == 0U) {
    return DivResult{n.lo / d, n.lo % d, false};  // the common case: the product fits in 64 bits
  }
  std::uint64_t r = n.hi;  // < d
  std::uint64_t q = 0U;
  for (std::uint32_t i = 0U; i < kWordBits; ++i) {
    const bool carry = (r >> 63U) != 0U;  // r * 2 would overflow 64 bits: then it exceeds d
    r = (r << 1U) | ((n.lo >> (63U - i)) & 1U);
    q <<= 1U;
    if (carry || r >= d) {
      r -= d;
      q |= 1U;
    }
  }
  return DivResult{q, r, false};
}

/// floor(a b / d), saturated at UINT64_MAX.
constexpr std::uint64_t mulDivFloor(std::uint64_t a, std::uint64_t b, std::uint64_t d) { return div(mul(a, b), d).q; }

/// ceil(a b / d), saturated at UINT64_MAX.
constexpr std::uint64_t mulDivCeil(std::uint64_t a, std::uint64_t b, std::uint64_t d) {
  const DivResult r = div(mul(a, b), d);
  if (r.saturated) {
    return UINT64_MAX;
  }
  return (r.r != 0U && r.q != UINT64_MAX) ? r.q + 1U : r.q;
}

}  // namespace rwtacho::core::wide
