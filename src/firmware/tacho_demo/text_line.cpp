// TextLine: decimal and hexadecimal digits with fixed-bound loops (10 and 8 digits at most).
#include "text_line.hpp"

namespace rwtacho::demo {

void TextLine::put(char c) {
  if (n_ < kCapacity) {
    buf_[n_] = c;
    n_ = n_ + 1U;
  } else {
    truncated_ = true;
  }
}

TextLine& TextLine::text(const char* s) {
  for (std::uint32_t i = 0U; i < kCapacity && s[i] != '\0'; ++i) {
    put(s[i]);
  }
  return *this;
}

TextLine& TextLine::u32(std::uint32_t v) {
  char digits[10] = {};
  std::uint32_t n = 0U;
  for (std::uint32_t i = 0U; i < 10U; ++i) {  // 2^32 - 1 has 10 digits
    digits[n] = static_cast<char>('0' + v % 10U);
    n = n + 1U;
    v /= 10U;
    if (v == 0U) {
      break;
    }
  }
  for (std::uint32_t i = 0U; i < n; ++i) {
    put(digits[n - 1U - i]);
  }
  return *this;
}

TextLine& TextLine::i32(std::int32_t v) {
  if (v < 0) {
    put('-');
    // magnitude in unsigned arithmetic: -INT32_MIN does not fit an int32
    return u32(0U - static_cast<std::uint32_t>(v));
  }
  return u32(static_cast<std::uint32_t>(v));
}

TextLine& TextLine::hex(std::uint32_t v) {
  put('0');
  put('x');
  for (std::uint32_t i = 0U; i < 8U; ++i) {
    const std::uint32_t nibble = (v >> (28U - 4U * i)) & 0xFU;
    put(static_cast<char>(nibble < 10U ? '0' + nibble : 'a' + (nibble - 10U)));
  }
  return *this;
}

}  // namespace rwtacho::demo
