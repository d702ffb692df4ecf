// a * b / d with a 128-bit intermediate, in portable 64-bit integer code: the M/T and T
// methods multiply an angle (Q16 spacings, up to 2^40) by a period in timer ticks (up to 2^30),
// which does not fit in 64 bits. No __int128 (absent on 32-bit targets): when the product fits
// in 64 bits (the common case) one 64-bit division (the same libgcc helper the core already
// uses on 32-bit targets), otherwise a shift-subtract division of at most 64 steps (from the
// quotient's first possible bit). mulDivFloor/Ceil take a 64-bit product when it fits (mul64).
//
// Worked example: mulDivFloor(1 << 16, 10'000, 30'000) = 21'845 (one count in Q16 is 65'536,
// 65'536 / 3 = 21'845.33, floor); mulDivCeil of the same is 21'846.
#pragma once

#include <cstdint>

#include "rwtacho/model/narrow_div.hpp"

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

/// The number of significant bits of x (0 for 0): six halving steps, no loop and no libgcc
/// call (__builtin_clzll is one on ARMv6-M, a callee the flight stack check cannot see).
constexpr std::uint32_t bitLength(std::uint64_t x) {
  std::uint32_t n = 0U;
  if ((x >> 32U) != 0U) {
    n += 32U;
    x >>= 32U;
  }
  if ((x >> 16U) != 0U) {
    n += 16U;
    x >>= 16U;
  }
  if ((x >> 8U) != 0U) {
    n += 8U;
    x >>= 8U;
  }
  if ((x >> 4U) != 0U) {
    n += 4U;
    x >>= 4U;
  }
  if ((x >> 2U) != 0U) {
    n += 2U;
    x >>= 2U;
  }
  if ((x >> 1U) != 0U) {
    n += 1U;
    x >>= 1U;
  }
  return n + static_cast<std::uint32_t>(x);  // x is 0 or 1 here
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
  std::uint64_t r = n.hi;  // < d, not 0
  std::uint64_t q = 0U;
  // While r has fewer bits than d it stays below d: the quotient's leading bits are 0 and the
  // loop would only shift n.lo's bits into r. Shift them in at once (0 <= skip <= 62).
  const std::uint32_t bitsD = bitLength(d);
  const std::uint32_t bitsR = bitLength(r);
  const std::uint32_t skip = bitsD > bitsR + 1U ? bitsD - bitsR - 1U : 0U;
  if (skip != 0U) {
    r = (r << skip) | (n.lo >> (kWordBits - skip));
  }
  for (std::uint32_t i = skip; i < kWordBits; ++i) {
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

/// a b into p when it fits in 64 bits (then true), from two 32 x 32 -> 64-bit products (one
/// factor must be below 2^32 for that); false, p untouched, when it does not fit. The fast path
/// of the mulDivs below: the pulse-health and learning arithmetic runs per captured edge, and
/// its products fit (docs/targets.md, "The step with a capture estimator").
constexpr bool mul64(std::uint64_t a, std::uint64_t b, std::uint64_t& p) {
  std::uint64_t narrow = a;
  std::uint64_t other = b;
  if ((narrow >> 32U) != 0U) {
    narrow = b;
    other = a;
  }
  if ((narrow >> 32U) != 0U) {
    return false;  // both factors >= 2^32: the product >= 2^64
  }
  const auto n = static_cast<std::uint32_t>(narrow);
  const std::uint64_t lo = std::uint64_t{n} * static_cast<std::uint32_t>(other);
  const std::uint64_t hi = std::uint64_t{n} * static_cast<std::uint32_t>(other >> 32U);
  if ((hi >> 32U) != 0U) {
    return false;
  }
  const std::uint64_t sum = lo + (hi << 32U);
  if (sum < lo) {
    return false;  // the sum carried into bit 64
  }
  p = sum;
  return true;
}

/// floor(a b / d), saturated at UINT64_MAX.
constexpr std::uint64_t mulDivFloor(std::uint64_t a, std::uint64_t b, std::uint64_t d) {
  std::uint64_t p = 0U;
  if (d != 0U && mul64(a, b, p)) {
    return fx::divU64(p, d);  // the 128-bit path's n.hi == 0 case, without building the U128
  }
  return div(mul(a, b), d).q;
}

/// ceil(a b / d), saturated at UINT64_MAX.
constexpr std::uint64_t mulDivCeil(std::uint64_t a, std::uint64_t b, std::uint64_t d) {
  std::uint64_t p = 0U;
  if (d != 0U && mul64(a, b, p)) {
    const std::uint64_t q = fx::divU64(p, d);
    return (p - q * d != 0U) ? q + 1U : q;  // q <= p < UINT64_MAX when the remainder is not 0
  }
  const DivResult r = div(mul(a, b), d);
  if (r.saturated) {
    return UINT64_MAX;
  }
  return (r.r != 0U && r.q != UINT64_MAX) ? r.q + 1U : r.q;
}

/// ceil(a b / 2^s) (s < 64), saturated at UINT64_MAX: mulDivCeil(a, b, 2^s) bit for bit, with a
/// shift for the division where the product fits in 64 bits (a Q16 or Q18 scale per edge).
constexpr std::uint64_t mulShrCeil(std::uint64_t a, std::uint64_t b, std::uint32_t s) {
  std::uint64_t p = 0U;
  if (mul64(a, b, p)) {
    const std::uint64_t q = p >> s;
    return (p & ((std::uint64_t{1} << s) - 1U)) != 0U ? q + 1U : q;  // q < 2^(64-s): no overflow
  }
  return mulDivCeil(a, b, std::uint64_t{1} << s);
}
}  // namespace rwtacho::core::wide
