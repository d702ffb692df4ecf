// Memory-mapped register access: one volatile 32-bit word at a fixed address (the peripherals of
// board.hpp). The only place the platform turns an address into a reference.
#pragma once

#include <cstdint>

namespace rwtacho::platform::mps2 {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

}  // namespace rwtacho::platform::mps2
