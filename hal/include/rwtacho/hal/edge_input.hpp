// Tacho edge input: the hardware line (or a simulator) that produces one event per tacho pulse.
//
// Interrupt path (no virtual call): the platform's edge interrupt handler calls, directly,
//     counter.ISR_onEdge();                      // no capture timer
//     counter.ISR_onEdgeCaptured(captureTicks);  // with a capture timer (optional per platform)
// on a core::PulseCounter it was given at attach time. A backend that drives the sink from a
// thread or from simulated time (platform/sim) calls the same two functions. The sink type is a
// template parameter of the backend (EdgeSink below names the contract), so the call inlines.
//
// Task-rate control (virtual, one implementation per platform, F Prime Os/ style): start and
// stop the edge source, ask what it can do.
#pragma once

#include <cstdint>

#include "rwtacho/hal/status.hpp"

namespace rwtacho::hal {

/// The contract an edge sink meets (core::PulseCounter does). Documentation, not a base class:
///   void ISR_onEdge();                               interrupt context, O(1), never blocks
///   void ISR_onEdgeCaptured(std::uint32_t ticks);    interrupt context, O(1), never blocks
struct EdgeSinkContract;

struct EdgeInputCaps {
  bool hasCaptureTimer;                 ///< ISR_onEdgeCaptured is called with a timer value
  std::uint32_t captureTicksPerSecond;  ///< capture timer rate; 0 if none
  std::uint8_t hardwareCounterBits;     ///< width of a hardware pulse counter; 0 if none
};

class EdgeInputControl {
 public:
  /// Task context, non-blocking. Enables the edge interrupt (or starts the simulated wheel).
  /// Ok, Busy (already started), NotSupported, IoError.
  virtual HalStatus start() = 0;
  /// Task context, non-blocking. Disables the edge interrupt. Ok or NotStarted.
  virtual HalStatus stop() = 0;
  /// Any context. What this input provides.
  virtual EdgeInputCaps caps() const = 0;

 protected:
  // Not deleted through the interface (backends are statically allocated): a protected
  // non-virtual destructor needs no deleting destructor, so no operator delete on bare metal.
  EdgeInputControl() = default;
  ~EdgeInputControl() = default;
  EdgeInputControl(const EdgeInputControl&) = default;
  EdgeInputControl& operator=(const EdgeInputControl&) = default;
};

/// A free-running hardware pulse counter (timer in external-clock mode, FPGA register).
class HardwarePulseCounter {
 public:
  /// Interrupt or task context, O(1), non-blocking: the raw register value. It wraps at
  /// 2^widthBits(); take differences with fx::wrappingDelta.
  virtual std::uint32_t read() const = 0;
  /// 8..32: the widths the flight core accepts (TachoConfig::counterWidthBits, validate()).
  virtual std::uint8_t widthBits() const = 0;

 protected:
  // Not deleted through the interface (backends are statically allocated): a protected
  // non-virtual destructor needs no deleting destructor, so no operator delete on bare metal.
  HardwarePulseCounter() = default;
  ~HardwarePulseCounter() = default;
  HardwarePulseCounter(const HardwarePulseCounter&) = default;
  HardwarePulseCounter& operator=(const HardwarePulseCounter&) = default;
};

}  // namespace rwtacho::hal
