// hal::CanPort on Linux SocketCAN: a raw CAN socket (<linux/can.h>, <linux/can/raw.h>; no other
// library), non-blocking (SOCK_NONBLOCK + poll), kernel receive timestamps (SO_TIMESTAMPNS:
// CLOCK_REALTIME, i.e. wall-clock time, not the monotonic clock of the sampling timer), the
// kernel's per-socket drop counter (SO_RXQ_OVFL), controller error frames (CAN_RAW_ERR_FILTER)
// turned into bus-state events, and a full transmit queue (ENOBUFS/EAGAIN) counted. Classic CAN.
//
// A missing or down interface fails open() with one message (errorText()) that names it and says
// how to create a vcan. An interface that goes down and up again is survived: receive() reports
// the ENETDOWN once (IoError, counted in stats().downEvents) and the socket keeps working.
//
// receive() takes frames from the kernel in batches (recvmmsg, up to kRxBatch per system call),
// so a caller that drains the socket after each poll() wake-up pays one call for all the frames
// queued then, and none for the final "empty" answer when the batch came back short. A caller
// polls eventDescriptor() only after receive() returned Timeout (frames already taken from the
// kernel are not visible to poll()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <ctime>
#include <linux/can.h>
#include <sys/socket.h>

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
  /// Sends frames[0..count) in order, as many per system call as the kernel takes (sendmmsg, up
  /// to kTxBatch); a frame the kernel does not take at once goes through send() with
  /// `timeoutUs`, counted the same way. Returns the number sent.
  std::uint32_t sendBatch(const hal::CanFrame* frames, std::uint32_t count, std::uint32_t timeoutUs);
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
  /// One recvmmsg: fills the batch; Ok with at least one frame, Timeout when none, or the error.
  hal::HalStatus fillBatch();
  void takeFrame(int i, hal::CanFrame& frame);

 public:
  static constexpr int kRxBatch = 32;
  static constexpr int kTxBatch = 16;

 private:
  static constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));
  struct RxSlot {
    can_frame cf;
    alignas(cmsghdr) char control[kControlBytes];
  };
  RxSlot rx_[kRxBatch] = {};
  mmsghdr rxMsg_[kRxBatch] = {};
  iovec rxIov_[kRxBatch] = {};
  int rxCount_ = 0;         ///< frames in the batch
  int rxNext_ = 0;          ///< the next one to hand out
  bool rxDrained_ = false;  ///< the last batch came back short: the queue was empty then
  int fd_ = -1;
  int errno_ = 0;
  hal::CanBusState state_ = hal::CanBusState::Unknown;
  SocketCanStats stats_{};
  char name_[16] = {};
  char error_[256] = {};
};

}  // namespace rwtacho::platform::linux_can
