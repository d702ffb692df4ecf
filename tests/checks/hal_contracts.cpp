// Flight rule: a backend of each hal/ contract costs nothing a flight target must not have.
//
// Not part of any program. One minimal final backend per interface, statically allocated the way
// a platform allocates them, so that this object holds each contract's vtable, constructors and
// destructors; check_symbols.py scans it on the host and on every cross target (ctest
// checks_symbols_hal, tests/checks/cross_build.sh). A public virtual destructor in an interface
// shows up here as a deleting destructor that needs operator delete.
#include <cstdint>

#include "rwtacho/hal/can_port.hpp"
#include "rwtacho/hal/edge_input.hpp"
#include "rwtacho/hal/sampling_tick.hpp"
#include "rwtacho/hal/time_base.hpp"

namespace rwtacho::hal::checks {

class MinimalTimeBase final : public TimeBase {
 public:
  std::uint64_t nowUs() const override { return 0U; }
  std::uint32_t resolutionNs() const override { return 1000U; }
};

class MinimalSamplingTick final : public SamplingTick {
 public:
  HalStatus attach(TickHandler, void*) override { return HalStatus::NotSupported; }
  HalStatus start(std::uint32_t) override { return HalStatus::NotSupported; }
  HalStatus stop() override { return HalStatus::NotStarted; }
  HalStatus waitForTick(std::uint32_t, std::uint32_t, std::uint32_t&) override { return HalStatus::NotStarted; }
};

class MinimalCanPort final : public CanPort {
 public:
  HalStatus open(const char*) override { return HalStatus::NotSupported; }
  HalStatus close() override { return HalStatus::NotStarted; }
  HalStatus setFilters(const CanFilter*, std::uint32_t) override { return HalStatus::NotSupported; }
  HalStatus send(const CanFrame&, std::uint32_t) override { return HalStatus::NotSupported; }
  HalStatus receive(CanFrame&, std::uint32_t) override { return HalStatus::NotSupported; }
  int lastErrno() const override { return 0; }
};

class MinimalEdgeInput final : public EdgeInputControl {
 public:
  HalStatus start() override { return HalStatus::NotSupported; }
  HalStatus stop() override { return HalStatus::NotStarted; }
  EdgeInputCaps caps() const override { return EdgeInputCaps{false, 0U, 0U}; }
};

class MinimalHardwareCounter final : public HardwarePulseCounter {
 public:
  std::uint32_t read() const override { return 0U; }
  std::uint8_t widthBits() const override { return 32U; }
};

namespace {
MinimalTimeBase gTimeBase;
MinimalSamplingTick gSamplingTick;
MinimalCanPort gCanPort;
MinimalEdgeInput gEdgeInput;
MinimalHardwareCounter gHardwareCounter;
}  // namespace

// Reached through the interfaces, as a flight image does: keeps every vtable in the object.
TimeBase& timeBase();
SamplingTick& samplingTick();
CanPort& canPort();
EdgeInputControl& edgeInput();
HardwarePulseCounter& hardwareCounter();
TimeBase& timeBase() { return gTimeBase; }
SamplingTick& samplingTick() { return gSamplingTick; }
CanPort& canPort() { return gCanPort; }
EdgeInputControl& edgeInput() { return gEdgeInput; }
HardwarePulseCounter& hardwareCounter() { return gHardwareCounter; }

}  // namespace rwtacho::hal::checks
