// hal::CanPort on Linux SocketCAN: a raw CAN socket (<linux/can.h>, <linux/can/raw.h>; no other
// library), non-blocking (SOCK_NONBLOCK + poll), kernel receive timestamps (SO_TIMESTAMPNS:
// CLOCK_REALTIME, i.e. wall-clock time, not the monotonic clock of the sampling timer), the
// kernel's per-socket drop counter (SO_RXQ_OVFL), controller error frames (CAN_RAW_ERR_FILTER)
// turned into bus-state events, and a full transmit queue (ENOBUFS/EAGAIN) counted. Classic CAN.
//
// A missing or down interface fails open() with one message (errorText()) that names it and says
// how to create a vcan. An interface that goes down and up again is survived: receive() reports
// the ENETDOWN once (IoError, counted in stats().downEvents) and the socket keeps working.
#pragma once

#include <cstdint>

#include "rwtacho/hal/can_port.hpp"

namespace rwtacho::platform::linux_can {

struct SocketCanStats {
  std::uint64_t rxFrames;
  std::uint64_t txFrames;
  std::uint32_t rxDropped;    ///< SO_RXQ_OVFL: frames the kernel dropped at this socket (total)
  std::uint32_t txDropped;    ///< frames not sent: the transmit queue stayed full (ENOBUFS/EAGAIN)
  std::uint32_t txErrors;     ///< other send failures (interface down, ...)
  std::uint32_t errorFrames;  ///< error frames received
  std::uint32_t controllerOverflows;
  std::uint32_t errorPassiveEvents;
  std::uint32_t errorWarningEvents;
  std::uint32_t busOffEvents;
  std::uint32_t restartedEvents;
  std::uint32_t downEvents;  ///< ENETDOWN seen
};

class SocketCanPort final : public hal::CanPort {
 public:
  SocketCanPort() = default;
  ~SocketCanPort();
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  hal::HalStatus open(const char* name) override;
  hal::HalStatus close() override;
  hal::HalStatus setFilters(const hal::CanFilter* filters, std::uint32_t count) override;
  hal::HalStatus send(const hal::CanFrame& frame, std::uint32_t timeoutUs) override;
  /// Error frames are returned too (frame.error set) after updating busState() and the stats.
  hal::HalStatus receive(hal::CanFrame& frame, std::uint32_t timeoutUs) override;
  int lastErrno() const override { return errno_; }
  hal::CanBusState busState() const override { return state_; }
  std::uint32_t filterCapacity() const override { return 0U; }
  int eventDescriptor() const override { return fd_; }

  /// Frames this socket sends are not received back by itself (CAN_RAW_RECV_OWN_MSGS off, the
  /// default); other sockets on the host see them (loopback on, the default).
  const SocketCanStats& stats() const { return stats_; }
  /// The last error in words, naming the interface ("" if none).
  const char* errorText() const { return error_; }
  const char* interfaceName() const { return name_; }

 private:
  hal::HalStatus fail(hal::HalStatus s, int err, const char* what);
  void onErrorFrame(const hal::CanFrame& f);
  int fd_ = -1;
  int errno_ = 0;
  hal::CanBusState state_ = hal::CanBusState::Unknown;
  SocketCanStats stats_{};
  char name_[16] = {};
  char error_[256] = {};
};

}  // namespace rwtacho::platform::linux_can
