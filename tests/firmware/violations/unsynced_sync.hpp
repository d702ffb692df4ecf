// Violation for the preemption stress (firmware/preempt_stress): a sync policy that publishes a
// two-word snapshot with no protocol at all (no sequence counter, no critical section) and
// reports every read consistent. An interrupt between the task's two loads tears the snapshot:
// the stress must see it (tests/firmware: firmware_preempt_stress_catches_unsynced).
#pragma once

#include <cstdint>

#include "rwtacho/core/sync.hpp"

namespace rwtacho::stress {

struct UnsyncedSync {
  class Word {
   public:
    void ISR_increment() { v_ = v_ + 1U; }
    void ISR_store(std::uint32_t x) { v_ = x; }
    std::uint32_t ISR_loadOwn() const { return v_; }
    std::uint32_t ISR_load() const { return v_; }
    std::uint32_t load() const { return v_; }

   private:
    volatile std::uint32_t v_ = 0U;
  };
  class Pair {
   public:
    void ISR_store(core::WordPair p) {
      a_ = p.a;
      b_ = p.b;
    }
    core::PairRead load() const {
      const std::uint32_t a = a_;
      const std::uint32_t b = b_;
      return core::PairRead{core::WordPair{a, b}, true};
    }

   private:
    volatile std::uint32_t a_ = 0U;
    volatile std::uint32_t b_ = 0U;
  };
};

}  // namespace rwtacho::stress
