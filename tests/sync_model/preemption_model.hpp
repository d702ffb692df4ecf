// A deterministic single-core preemption model for the ISR -> task handoff policies of
// include/rwtacho/core/sync.hpp.
//
// On a Cortex-M an interrupt may preempt the task before any instruction, and it runs to
// completion before the task resumes (the task never preempts an interrupt). The model makes
// every shared-memory access of the task a preemption point: StepAtomic (for BasicAtomicSync)
// and StepCell (for CriticalSectionSync) call Scheduler::point() before each load. A schedule
// says before which point each pending write (an ISR_ call) fires; the enumerator in
// test_sync_model.cpp runs the real protocol code under every schedule of one read against
// one, two, ... writes. A critical-section guard (ModelCs) masks interrupts: a write scheduled
// inside it is pended and fires when the guard is released, as on the hardware (PRIMASK).
//
// What the model does not cover: the weak memory order of a multi-core host (the writer's own
// stores are atomic here). That part is the real-thread test of tests/core/test_sync.cpp, run
// under ThreadSanitizer by the host-tsan preset.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace rwtacho::sync_model {

class Scheduler {
 public:
  /// `fireBefore[k]`: the point before which write k fires (non-decreasing; a value beyond the
  /// read's last point means "after the read"). `isr(k)` performs write k.
  Scheduler(std::vector<std::size_t> fireBefore, std::function<void(std::size_t)> isr)
      : fireBefore_(std::move(fireBefore)), isr_(std::move(isr)) {}

  /// The scheduler of the running schedule (one at a time: the model is single-threaded).
  static Scheduler*& current() {
    static Scheduler* s = nullptr;
    return s;
  }

  /// Called by the task before each shared access. Runs every write due here unless masked.
  void point() {
    if (inIsr_) {
      return;  // the interrupt runs to completion: no preemption points inside it
    }
    deliverDue();
    ++points_;
  }
  void mask() { ++masked_; }
  /// Leaving the critical section: a pended interrupt fires now (before the task's next access).
  void unmask() {
    --masked_;
    deliverDue();
  }
  bool inIsr() const { return inIsr_; }
  std::size_t points() const { return points_; }
  std::size_t fired() const { return next_; }
  /// Writes that fired after the read started (the read began at point 0).
  std::size_t firedDuringRead() const { return firedDuring_; }
  /// Fires the writes the read never reached (so the final state is the same in every schedule).
  void finish() {
    for (; next_ < fireBefore_.size(); ++next_) {
      fire(next_);
    }
  }

 private:
  void deliverDue() {
    while (masked_ == 0 && next_ < fireBefore_.size() && fireBefore_[next_] <= points_) {
      if (points_ > 0) {
        ++firedDuring_;
      }
      fire(next_++);
    }
  }
  void fire(std::size_t k) {
    inIsr_ = true;
    isr_(k);
    inIsr_ = false;
  }
  std::vector<std::size_t> fireBefore_;
  std::function<void(std::size_t)> isr_;
  std::size_t next_ = 0;
  std::size_t points_ = 0;
  std::size_t firedDuring_ = 0;
  int masked_ = 0;
  bool inIsr_ = false;
};

inline void preemptionPoint() {
  if (Scheduler* s = Scheduler::current()) {
    s->point();
  }
}

/// std::atomic's interface as BasicAtomicSync uses it; every load by the task is a preemption
/// point. Stores come from the ISR (no point: it is not preempted). The memory order is ignored:
/// on one core every access is sequentially consistent.
template <typename T>
class StepAtomic {
 public:
  constexpr StepAtomic(T v) : v_(v) {}  // NOLINT: same implicit construction as std::atomic
  T load(std::memory_order = std::memory_order_seq_cst) const {
    preemptionPoint();
    return v_;
  }
  void store(T v, std::memory_order = std::memory_order_seq_cst) {
    preemptionPoint();
    v_ = v;
  }

 private:
  T v_;
};

/// The volatile word of CriticalSectionSync with a preemption point before each access.
class StepCell {
 public:
  StepCell(std::uint32_t v) : v_(v) {}  // NOLINT: same as `volatile std::uint32_t x = 0U`
  operator std::uint32_t() const {      // NOLINT: reads like the volatile word it stands for
    preemptionPoint();
    return v_;
  }
  StepCell& operator=(std::uint32_t v) {
    preemptionPoint();
    v_ = v;
    return *this;
  }

 private:
  std::uint32_t v_;
};

/// The platform's interrupt mask (PRIMASK on a Cortex-M0): masks the model's interrupts.
struct ModelCs {
  class Guard {
   public:
    Guard() {
      preemptionPoint();  // the interrupt may come just before the mask is set
      if (Scheduler* s = Scheduler::current()) {
        s->mask();
      }
    }
    ~Guard() {
      if (Scheduler* s = Scheduler::current()) {
        s->unmask();
      }
    }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
  };
};

/// A broken platform whose "mask" masks nothing: the model must find the torn reads it allows.
struct NoMaskCs {
  class Guard {
   public:
    Guard() = default;
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
  };
};

}  // namespace rwtacho::sync_model
