// Memory-mapped register access: one volatile 32-bit word at a fixed address (the peripherals of
// board.hpp), and a peripheral's register block, its words at offsets from the instance's base
// (the register maps of Arm DDI 0479C). The only place the platform turns an address into a
// reference.
#pragma once

#include <cstdint>

namespace rwtacho::platform::mps2 {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// One peripheral instance: `block[kOffset]` is its register `kOffset` bytes from the base.
class RegisterBlock {
 public:
  explicit constexpr RegisterBlock(std::uintptr_t base) : base_(base) {}
  volatile std::uint32_t& operator[](std::uintptr_t offset) const { return reg(base_ + offset); }

 private:
  std::uintptr_t base_;
};

}  // namespace rwtacho::platform::mps2
