// Violation: recursion (mutual, so the compiler cannot turn it into a loop behind our back).
#include <cstdint>

std::uint32_t walkEven(std::uint32_t n);
std::uint32_t walkOdd(std::uint32_t n);
__attribute__((noinline)) std::uint32_t walkEven(std::uint32_t n) { return n == 0U ? 0U : 1U + walkOdd(n - 1U); }
__attribute__((noinline)) std::uint32_t walkOdd(std::uint32_t n) { return n == 0U ? 1U : 2U + walkEven(n - 1U); }
