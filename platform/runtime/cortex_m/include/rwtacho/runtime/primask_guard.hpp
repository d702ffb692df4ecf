// The critical section of a Cortex-M without lock-free atomics (Cortex-M0/M0+): PRIMASK masks
// every configurable interrupt. The CS policy of core::CriticalSectionSync<PrimaskCriticalSection>:
// the task's snapshot reads run under Guard; an interrupt that arrives meanwhile is pended and
// taken at the unmask. Restores the previous mask, so guards nest.
#pragma once

#include <cstdint>

namespace rwtacho::runtime {

struct PrimaskCriticalSection {
  class Guard {
   public:
    Guard() : saved_(primask()) { __asm volatile("cpsid i" ::: "memory"); }
    ~Guard() {
      if ((saved_ & 1U) == 0U) {
        __asm volatile("cpsie i" ::: "memory");
      }
    }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;

   private:
    static std::uint32_t primask() {
      std::uint32_t v = 0U;
      __asm volatile("mrs %0, primask" : "=r"(v)::"memory");
      return v;
    }
    std::uint32_t saved_;
  };
};

}  // namespace rwtacho::runtime
