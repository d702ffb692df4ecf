// Fake of hal::CanPort (hal/include/rwtacho/hal/can_port.hpp): a loopback with fixed-size queues
// (no heap). Frames sent are kept for the test to inspect; frames the test injects are received.
// Filters follow the contract: a frame passes when (id & mask) == (filter.id & mask).
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/hal/can_port.hpp"

namespace rwtacho::fakes {

class FakeCanPort final : public hal::CanPort {
 public:
  static constexpr std::uint32_t kCapacity = 64U;
  static constexpr std::uint32_t kMaxFilters = 16U;

  hal::HalStatus open(const char* name) override {
    if (name == nullptr || name[0] == '\0') {
      return hal::HalStatus::InvalidArgument;
    }
    if (open_) {
      return hal::HalStatus::Busy;
    }
    open_ = true;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus close() override {
    if (!open_) {
      return hal::HalStatus::NotStarted;
    }
    open_ = false;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus setFilters(const hal::CanFilter* filters, std::uint32_t count) override {
    if (count > kMaxFilters || (count > 0U && filters == nullptr)) {
      return hal::HalStatus::InvalidArgument;
    }
    for (std::uint32_t i = 0U; i < kMaxFilters; ++i) {
      filters_[i] = (i < count) ? filters[i] : hal::CanFilter{0U, 0U, false};
    }
    filterCount_ = count;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus send(const hal::CanFrame& frame, std::uint32_t /*timeoutUs*/) override {
    if (!open_) {
      return hal::HalStatus::NotStarted;
    }
    if (frame.dlc > 8U) {
      return hal::HalStatus::InvalidArgument;
    }
    if (sentCount_ >= kCapacity) {
      return hal::HalStatus::Timeout;  // TX queue full: nothing sent before the timeout
    }
    sent_[sentCount_] = frame;
    ++sentCount_;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus receive(hal::CanFrame& frame, std::uint32_t /*timeoutUs*/) override {
    if (!open_) {
      return hal::HalStatus::NotStarted;
    }
    for (; rxHead_ < rxCount_; ++rxHead_) {  // bounded by kCapacity
      if (passes(rx_[rxHead_])) {
        frame = rx_[rxHead_];
        ++rxHead_;
        return hal::HalStatus::Ok;
      }
    }
    return hal::HalStatus::Timeout;
  }
  int lastErrno() const override { return 0; }

  /// Test side: a frame arrives from the bus. False when the RX queue is full.
  bool inject(const hal::CanFrame& frame) {
    if (rxCount_ >= kCapacity) {
      return false;
    }
    rx_[rxCount_] = frame;
    ++rxCount_;
    return true;
  }
  std::uint32_t sentCount() const { return sentCount_; }
  const hal::CanFrame& sent(std::uint32_t i) const { return sent_[i]; }

 private:
  bool passes(const hal::CanFrame& f) const {
    if (filterCount_ == 0U) {
      return true;
    }
    for (std::uint32_t i = 0U; i < filterCount_; ++i) {
      const hal::CanFilter& flt = filters_[i];
      if (flt.extended == f.extended && (f.id & flt.mask) == (flt.id & flt.mask)) {
        return true;
      }
    }
    return false;
  }

  bool open_ = false;
  std::array<hal::CanFilter, kMaxFilters> filters_{};
  std::uint32_t filterCount_ = 0U;
  std::array<hal::CanFrame, kCapacity> sent_{};
  std::uint32_t sentCount_ = 0U;
  std::array<hal::CanFrame, kCapacity> rx_{};
  std::uint32_t rxCount_ = 0U;
  std::uint32_t rxHead_ = 0U;
};

}  // namespace rwtacho::fakes
