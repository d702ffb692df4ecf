// A fake critical section for core::CriticalSectionSync<CS> (include/rwtacho/core/sync.hpp).
//
// On a Cortex-M0 the platform's CS::Guard saves PRIMASK and masks interrupts; here the guard only
// counts, so tests can prove who takes it: every task-side read exactly once, never an ISR_
// function (an interrupt handler must not mask and unmask interrupts on its own account).
// `inIsr` lets a test mark the stretch of code that plays the interrupt: a guard taken while it is
// set is counted in `takenInIsr`.
#pragma once

#include <cstdint>

namespace rwtacho::fakes {

struct CountingCriticalSection {
  static inline std::uint32_t entered = 0U;     ///< guards constructed
  static inline std::uint32_t exited = 0U;      ///< guards destroyed
  static inline std::uint32_t depth = 0U;       ///< guards alive now
  static inline std::uint32_t maxDepth = 0U;    ///< deepest nesting seen
  static inline std::uint32_t takenInIsr = 0U;  ///< guards taken while `inIsr` was set
  static inline bool inIsr = false;

  static void reset() {
    entered = 0U;
    exited = 0U;
    depth = 0U;
    maxDepth = 0U;
    takenInIsr = 0U;
    inIsr = false;
  }

  class Guard {
   public:
    Guard() {
      ++entered;
      ++depth;
      maxDepth = depth > maxDepth ? depth : maxDepth;
      if (inIsr) {
        ++takenInIsr;
      }
    }
    ~Guard() {
      ++exited;
      --depth;
    }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
    Guard(Guard&&) = delete;
    Guard& operator=(Guard&&) = delete;
  };
};

/// RAII marker for "this code plays the interrupt handler".
class IsrScope {
 public:
  IsrScope() { CountingCriticalSection::inIsr = true; }
  ~IsrScope() { CountingCriticalSection::inIsr = false; }
  IsrScope(const IsrScope&) = delete;
  IsrScope& operator=(const IsrScope&) = delete;
  IsrScope(IsrScope&&) = delete;
  IsrScope& operator=(IsrScope&&) = delete;
};

}  // namespace rwtacho::fakes
