// Fake of hal::SamplingTick (hal/include/rwtacho/hal/sampling_tick.hpp). The test fires ticks
// with fire(); waitForTick() never blocks: it answers from the ticks fired so far, following the
// contract (newest tick only, Timeout when none is newer, NotStarted when stopped).
#pragma once

#include <cstdint>

#include "rwtacho/hal/sampling_tick.hpp"

namespace rwtacho::fakes {

class FakeSamplingTick final : public hal::SamplingTick {
 public:
  hal::HalStatus start(std::uint32_t periodUs) override {
    if (running_) {
      return hal::HalStatus::Busy;
    }
    if (periodUs == 0U) {
      return hal::HalStatus::InvalidArgument;
    }
    running_ = true;
    periodUs_ = periodUs;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus stop() override {
    if (!running_) {
      return hal::HalStatus::NotStarted;
    }
    running_ = false;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus waitForTick(std::uint32_t lastSeenSeq, std::uint32_t timeoutUs, std::uint32_t& seq) override {
    lastTimeoutUs_ = timeoutUs;
    if (!running_) {
      return hal::HalStatus::NotStarted;
    }
    if (seq_ == lastSeenSeq) {
      return hal::HalStatus::Timeout;
    }
    seq = seq_;
    return hal::HalStatus::Ok;
  }

  /// Test side: `n` timer interrupts happened.
  void fire(std::uint32_t n = 1U) { seq_ += n; }
  std::uint32_t periodUs() const { return periodUs_; }
  std::uint32_t lastTimeoutUs() const { return lastTimeoutUs_; }
  bool running() const { return running_; }

 private:
  bool running_ = false;
  std::uint32_t periodUs_ = 0U;
  std::uint32_t seq_ = 0U;
  std::uint32_t lastTimeoutUs_ = 0U;
};

}  // namespace rwtacho::fakes
