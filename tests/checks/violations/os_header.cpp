// Violation: an OS/POSIX header (and call) in flight code.
#include <cstdint>
#include <unistd.h>

std::uint32_t napAndCount(std::uint32_t n);
std::uint32_t napAndCount(std::uint32_t n) {
  (void)usleep(n);
  return n + 1U;
}
