// Stub backends: every call answers NotSupported (F Prime *Stub.cpp). They let the core and the
// tools link on any platform, and the host platform reuses StubCanPort where the kernel has no
// CAN support.
#pragma once

#include "rwtacho/hal/can_port.hpp"
#include "rwtacho/hal/sampling_tick.hpp"
#include "rwtacho/hal/time_base.hpp"

namespace rwtacho::platform {

class StubTimeBase final : public hal::TimeBase {
 public:
  std::uint64_t nowUs() const override { return 0U; }
  std::uint32_t resolutionNs() const override { return 0U; }
};

class StubSamplingTick final : public hal::SamplingTick {
 public:
  hal::HalStatus attach(hal::TickHandler, void*) override { return hal::HalStatus::NotSupported; }
  hal::HalStatus start(std::uint32_t) override { return hal::HalStatus::NotSupported; }
  hal::HalStatus stop() override { return hal::HalStatus::NotStarted; }
  hal::HalStatus waitForTick(std::uint32_t, std::uint32_t, std::uint32_t&) override {
    return hal::HalStatus::NotStarted;
  }
};

class StubCanPort final : public hal::CanPort {
 public:
  hal::HalStatus open(const char*) override { return hal::HalStatus::NotSupported; }
  hal::HalStatus close() override { return hal::HalStatus::NotStarted; }
  hal::HalStatus setFilters(const hal::CanFilter*, std::uint32_t) override { return hal::HalStatus::NotSupported; }
  hal::HalStatus send(const hal::CanFrame&, std::uint32_t) override { return hal::HalStatus::NotSupported; }
  hal::HalStatus receive(hal::CanFrame&, std::uint32_t) override { return hal::HalStatus::NotSupported; }
  int lastErrno() const override { return 0; }
};

}  // namespace rwtacho::platform
