// CAN port: classic CAN 2.0 frames to and from the bus (SocketCAN on Linux, a controller on an
// MCU). Used at task rate by the telemetry and the wheel node (../shared/ROADMAP.md).
//
// Return convention of send/receive (OpenCyphal SocketCAN style): HalStatus::Ok on success,
// Timeout when nothing could be done before the timeout, a negative HalStatus on error; the
// backend's errno, where there is one, is in lastErrno(). Caller-provided buffers only.
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/hal/status.hpp"

namespace rwtacho::hal {

struct CanFrame {
  std::uint32_t id;                  ///< 11-bit (standard) or 29-bit (extended) identifier
  bool extended;                     ///< 29-bit identifier
  bool rtr;                          ///< remote transmission request
  bool error;                        ///< an error frame reported by the controller/kernel
  std::uint8_t dlc;                  ///< 0..8 data bytes
  std::array<std::uint8_t, 8> data;  ///< payload; bytes beyond dlc are zero
  std::uint64_t timestampUs;         ///< receive time (kernel/controller timestamp), 0 if none
};

/// The controller's error state (ISO 11898-1 fault confinement), as last reported.
enum class CanBusState : std::uint8_t {
  Unknown,  ///< the backend cannot tell
  Active,   ///< error-active: normal
  Warning,  ///< an error counter passed 96
  Passive,  ///< error-passive: an error counter passed 127
  BusOff,   ///< bus-off: the controller left the bus (until restarted)
  Down,     ///< the interface is down
};

/// A receive filter: a frame passes when (frame.id & mask) == (id & mask).
struct CanFilter {
  std::uint32_t id;
  std::uint32_t mask;
  bool extended;
};

class CanPort {
 public:
  /// Task context, non-blocking. Opens the interface `name` (e.g. "vcan0", "can1").
  /// Ok, InvalidArgument (no such interface), NotSupported (no CAN on this platform), IoError.
  virtual HalStatus open(const char* name) = 0;
  virtual HalStatus close() = 0;
  /// Task context. Installs up to `count` filters (replacing earlier ones); 0 filters: pass all.
  virtual HalStatus setFilters(const CanFilter* filters, std::uint32_t count) = 0;
  /// Task context, blocking up to `timeoutUs` (0: non-blocking).
  virtual HalStatus send(const CanFrame& frame, std::uint32_t timeoutUs) = 0;
  /// Task context, blocking up to `timeoutUs` (0: non-blocking). Fills `frame` on Ok.
  virtual HalStatus receive(CanFrame& frame, std::uint32_t timeoutUs) = 0;
  /// The backend's last OS error number (0 if none or not applicable).
  virtual int lastErrno() const = 0;

  // Additions for a real bus (defaults keep existing backends compiling unchanged).
  /// Any context. The controller's error state as last reported (error frames, link state).
  virtual CanBusState busState() const { return CanBusState::Unknown; }
  /// Any context. Acceptance filters the controller holds (setFilters takes at most this many);
  /// 0: no fixed limit (software filtering, e.g. SocketCAN).
  virtual std::uint32_t filterCapacity() const { return 0U; }
  /// Task context. A descriptor an event loop can wait on for received frames (poll/epoll on
  /// Linux), or -1 where there is none (an MCU: use receive() with a timeout or an interrupt).
  virtual int eventDescriptor() const { return -1; }

 protected:
  // Not deleted through the interface (backends are statically allocated): a protected
  // non-virtual destructor needs no deleting destructor, so no operator delete on bare metal.
  CanPort() = default;
  ~CanPort() = default;
  CanPort(const CanPort&) = default;
  CanPort& operator=(const CanPort&) = default;
};

}  // namespace rwtacho::hal
