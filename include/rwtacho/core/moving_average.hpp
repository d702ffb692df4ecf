// Moving average of counts over a window of samples: O(1) per push with a running sum.
//
// Each entry is (count, periods): a sample that spans several sampling periods (the task ran
// late) stays exact, because the average is sum(count) / sum(periods), not a mean of entries.
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/core/config.hpp"

namespace rwtacho::core {

template <std::uint16_t Capacity = cfg::kMaxWindow>
class MovingWindow {
  static_assert(Capacity >= 1U, "window capacity must be at least 1");

 public:
  /// Task context. Sets the runtime length (1..Capacity, clamped) and empties the window.
  void reset(std::uint16_t length) {
    length_ = (length < 1U) ? std::uint16_t{1U} : ((length > Capacity) ? Capacity : length);
    head_ = 0U;
    fill_ = 0U;
    sumCounts_ = 0U;
    sumPeriods_ = 0U;
  }

  /// Task context. O(1): adds one entry, drops the oldest when full.
  void push(std::uint32_t count, std::uint16_t periods) {
    if (fill_ == length_) {
      const Entry& old = entries_[tail()];
      sumCounts_ -= old.count;
      sumPeriods_ -= old.periods;
    } else {
      ++fill_;
    }
    entries_[head_] = Entry{count, periods};
    head_ = static_cast<std::uint16_t>(head_ + 1U);
    if (head_ == length_) {
      head_ = 0U;  // no division on the step path
    }
    sumCounts_ += count;
    sumPeriods_ += periods;
  }

  std::uint64_t sumCounts() const { return sumCounts_; }
  std::uint32_t sumPeriods() const { return sumPeriods_; }
  std::uint16_t fill() const { return fill_; }
  std::uint16_t length() const { return length_; }
  bool full() const { return fill_ == length_; }

 private:
  struct Entry {
    std::uint32_t count;
    std::uint16_t periods;
  };
  // Index of the oldest entry once the window is full (head_ has wrapped onto it).
  std::uint16_t tail() const { return head_; }

  std::array<Entry, Capacity> entries_{};
  std::uint16_t length_ = 1U;
  std::uint16_t head_ = 0U;
  std::uint16_t fill_ = 0U;
  std::uint64_t sumCounts_ = 0U;
  std::uint32_t sumPeriods_ = 0U;
};

}  // namespace rwtacho::core
