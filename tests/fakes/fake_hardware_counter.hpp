// Fake of hal::HardwarePulseCounter (hal/include/rwtacho/hal/edge_input.hpp): a free-running
// register of 1..32 bits that a test advances by whole pulses. Only the low `widthBits` bits are
// meaningful; `garbageHighBits` puts junk above them, as a bus read of a narrow register may.
#pragma once

#include <cstdint>

#include "rwtacho/hal/edge_input.hpp"

namespace rwtacho::fakes {

class FakeHardwarePulseCounter final : public hal::HardwarePulseCounter {
 public:
  explicit FakeHardwarePulseCounter(std::uint8_t widthBits, std::uint32_t start = 0U,
                                    std::uint32_t garbageHighBits = 0U)
      : width_(widthBits), value_(start & mask()), garbage_(garbageHighBits & ~mask()) {}

  /// Test side: `pulses` more edges arrived.
  void advance(std::uint64_t pulses) { value_ = static_cast<std::uint32_t>((value_ + pulses) & mask()); }

  std::uint32_t read() const override { return value_ | garbage_; }
  std::uint8_t widthBits() const override { return width_; }

 private:
  std::uint32_t mask() const { return width_ >= 32U ? 0xFFFFFFFFU : ((std::uint32_t{1} << width_) - 1U); }
  std::uint8_t width_;
  std::uint32_t value_;
  std::uint32_t garbage_;
};

}  // namespace rwtacho::fakes
