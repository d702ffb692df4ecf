// SocketCAN backend of hal::CanPort (platform/linux/socketcan_port.hpp).
#include "rwtacho/platform/linux/socketcan_port.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

namespace rwtacho::platform::linux_can {
namespace {

int toPollMs(std::uint32_t timeoutUs) { return static_cast<int>((timeoutUs + 999U) / 1000U); }

/// The kernel's frame for `frame`; false for a frame that cannot be sent (error flag, DLC or id
/// out of range).
bool toCanFrame(const hal::CanFrame& frame, can_frame& cf) {
  if (frame.dlc > 8U || frame.error || (!frame.extended && frame.id > CAN_SFF_MASK) || frame.id > CAN_EFF_MASK) {
    return false;
  }
  cf = can_frame{};
  cf.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U) | (frame.rtr ? CAN_RTR_FLAG : 0U);
  cf.can_dlc = frame.dlc;
  std::memcpy(cf.data, frame.data.data(), frame.dlc);
  return true;
}

}  // namespace

SocketCanPort::~SocketCanPort() { (void)close(); }

hal::HalStatus SocketCanPort::fail(hal::HalStatus s, int err, const char* what) {
  errno_ = err;
  std::snprintf(error_, sizeof error_, "%s: %s%s%s", name_[0] != '\0' ? name_ : "CAN", what, err != 0 ? ": " : "",
                err != 0 ? std::strerror(err) : "");
  return s;
}

hal::HalStatus SocketCanPort::open(const char* name) {
  if (fd_ >= 0) {
    return hal::HalStatus::Busy;
  }
  error_[0] = '\0';
  if (name == nullptr || std::strlen(name) == 0U || std::strlen(name) >= sizeof name_) {
    return fail(hal::HalStatus::InvalidArgument, 0, "not a valid interface name");
  }
  std::snprintf(name_, sizeof name_, "%s", name);
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT) {
      return fail(hal::HalStatus::NotSupported, e,
                  "this kernel has no SocketCAN (socket(PF_CAN) failed; modprobe can can-raw vcan, or run the "
                  "tests in the VM: scripts/ci/can-vm.sh)");
    }
    return fail(hal::HalStatus::IoError, e, "socket(PF_CAN) failed");
  }
  const unsigned index = ::if_nametoindex(name);
  if (index == 0U) {
    const int e = errno;
    ::close(fd);
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "no such CAN interface (create a virtual one: ip link add dev %s type vcan && ip link set up %s)",
                  name, name);
    return fail(hal::HalStatus::InvalidArgument, e == ENODEV ? 0 : e, msg);
  }
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", name);
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) {
    ::close(fd);
    char msg[160];
    std::snprintf(msg, sizeof msg, "the interface is down (bring it up: ip link set up %s)", name);
    return fail(hal::HalStatus::IoError, 0, msg);
  }
  const int on = 1;
  const can_err_mask_t errMask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_PROT |
                                 CAN_ERR_ACK | CAN_ERR_BUSERROR;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0 ||
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errMask, sizeof errMask) != 0) {
    const int e = errno;
    ::close(fd);
    return fail(hal::HalStatus::IoError, e, "setsockopt failed");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd);
    return fail(hal::HalStatus::IoError, e, "bind failed");
  }
  fd_ = fd;
  errno_ = 0;
  state_ = hal::CanBusState::Active;
  stats_ = SocketCanStats{};
  return hal::HalStatus::Ok;
}

hal::HalStatus SocketCanPort::close() {
  if (fd_ < 0) {
    return hal::HalStatus::NotStarted;
  }
  ::close(fd_);
  fd_ = -1;
  rxCount_ = 0;  // frames taken from the closed socket are not handed out
  rxNext_ = 0;
  rxDrained_ = false;
  state_ = hal::CanBusState::Unknown;
  return hal::HalStatus::Ok;
}

hal::HalStatus SocketCanPort::setFilters(const hal::CanFilter* filters, std::uint32_t count) {
  if (fd_ < 0) {
    return hal::HalStatus::NotStarted;
  }
  constexpr std::uint32_t kMax = 64U;
  if (count > kMax || (count > 0U && filters == nullptr)) {
    return fail(hal::HalStatus::InvalidArgument, 0, "too many filters (at most 64)");
  }
  can_filter f[kMax];
  for (std::uint32_t i = 0U; i < count; ++i) {
    const std::uint32_t flag = filters[i].extended ? CAN_EFF_FLAG : 0U;
    f[i].can_id = (filters[i].id & (filters[i].extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | flag;
    // match the frame format too, and never let remote frames through a data filter
    f[i].can_mask = (filters[i].mask & CAN_EFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  // 0 filters: pass all (the kernel's default filter is "all", restored with one 0/0 filter)
  can_filter all{0U, 0U};
  const void* p = count == 0U ? static_cast<const void*>(&all) : static_cast<const void*>(f);
  const socklen_t len = static_cast<socklen_t>((count == 0U ? 1U : count) * sizeof(can_filter));
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, p, len) != 0) {
    return fail(hal::HalStatus::IoError, errno, "CAN_RAW_FILTER failed");
  }
  return hal::HalStatus::Ok;
}

hal::HalStatus SocketCanPort::send(const hal::CanFrame& frame, std::uint32_t timeoutUs) {
  if (fd_ < 0) {
    return hal::HalStatus::NotStarted;
  }
  can_frame cf{};
  if (!toCanFrame(frame, cf)) {
    return hal::HalStatus::InvalidArgument;
  }
  for (int attempt = 0; attempt < 2; ++attempt) {
    const ssize_t n = ::write(fd_, &cf, sizeof cf);
    if (n == static_cast<ssize_t>(sizeof cf)) {
      ++stats_.txFrames;
      if (state_ == hal::CanBusState::Down) {
        state_ = hal::CanBusState::Active;  // the interface is back up
      }
      return hal::HalStatus::Ok;
    }
    const int e = n < 0 ? errno : EIO;
    if (e != EAGAIN && e != ENOBUFS) {
      ++stats_.txErrors;
      if (e == ENETDOWN && state_ != hal::CanBusState::Down) {
        ++stats_.downEvents;  // the kernel reports a down interface to whichever call comes first
        state_ = hal::CanBusState::Down;
      }
      return fail(hal::HalStatus::IoError, e, "send failed");
    }
    // Full transmit queue. ENOBUFS does not make poll() wait (the socket stays "writable"),
    // so wait the timeout out once and try again.
    if (attempt == 0 && timeoutUs > 0U) {
      pollfd p{fd_, POLLOUT, 0};
      (void)::poll(&p, 1, toPollMs(timeoutUs));
      if (e == ENOBUFS) {
        timespec ts{0, static_cast<long>(timeoutUs % 1000000U) * 1000L};
        ts.tv_sec = static_cast<time_t>(timeoutUs / 1000000U);
        (void)::nanosleep(&ts, nullptr);
      }
      continue;
    }
    break;
  }
  ++stats_.txDropped;
  errno_ = ENOBUFS;
  return hal::HalStatus::Timeout;
}

std::uint32_t SocketCanPort::sendBatch(const hal::CanFrame* frames, std::uint32_t count, std::uint32_t timeoutUs) {
  std::uint32_t sent = 0U;
  std::uint32_t i = 0U;
  while (fd_ >= 0 && i < count) {  // each pass takes at least one frame
    can_frame cf[kTxBatch];
    iovec iov[kTxBatch];
    mmsghdr m[kTxBatch];
    unsigned n = 0U;
    while (n < static_cast<unsigned>(kTxBatch) && i + n < count && toCanFrame(frames[i + n], cf[n])) {
      iov[n] = iovec{&cf[n], sizeof cf[n]};
      m[n] = mmsghdr{};
      m[n].msg_hdr.msg_iov = &iov[n];
      m[n].msg_hdr.msg_iovlen = 1;
      ++n;
    }
    const int r = n > 0U ? ::sendmmsg(fd_, m, n, MSG_DONTWAIT) : 0;
    if (r > 0) {
      stats_.txFrames += static_cast<std::uint64_t>(r);
      sent += static_cast<std::uint32_t>(r);
      i += static_cast<std::uint32_t>(r);
      if (state_ == hal::CanBusState::Down) {
        state_ = hal::CanBusState::Active;  // the interface is back up
      }
      continue;
    }
    // frame i was not taken (not sendable, a full queue, an error): send() waits, retries and
    // counts it exactly as a single send would
    if (send(frames[i], timeoutUs) == hal::HalStatus::Ok) {
      ++sent;
    }
    ++i;
  }
  return sent;
}

void SocketCanPort::onErrorFrame(const hal::CanFrame& f) {
  ++stats_.errorFrames;
  const std::uint32_t cls = f.id;
  if ((cls & CAN_ERR_BUSOFF) != 0U) {
    ++stats_.busOffEvents;
    state_ = hal::CanBusState::BusOff;
  }
  if ((cls & CAN_ERR_RESTARTED) != 0U) {
    ++stats_.restartedEvents;
    state_ = hal::CanBusState::Active;
  }
  if ((cls & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t c = f.data[1];
    if ((c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0U) {
      ++stats_.controllerOverflows;
    }
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      ++stats_.errorPassiveEvents;
      state_ = hal::CanBusState::Passive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
      ++stats_.errorWarningEvents;
      state_ = hal::CanBusState::Warning;
    }
#ifdef CAN_ERR_CRTL_ACTIVE
    if ((c & CAN_ERR_CRTL_ACTIVE) != 0U) {
      state_ = hal::CanBusState::Active;
    }
#endif
  }
}

hal::HalStatus SocketCanPort::fillBatch() {
  for (int k = 0; k < kRxBatch; ++k) {
    rxIov_[k] = iovec{&rx_[k].cf, sizeof rx_[k].cf};
    rxMsg_[k] = mmsghdr{};
    rxMsg_[k].msg_hdr.msg_iov = &rxIov_[k];
    rxMsg_[k].msg_hdr.msg_iovlen = 1;
    rxMsg_[k].msg_hdr.msg_control = rx_[k].control;
    rxMsg_[k].msg_hdr.msg_controllen = sizeof rx_[k].control;
  }
  rxCount_ = 0;
  rxNext_ = 0;
  const int n = ::recvmmsg(fd_, rxMsg_, kRxBatch, MSG_DONTWAIT, nullptr);
  if (n > 0) {
    rxCount_ = n;
    rxDrained_ = n < kRxBatch;
    return hal::HalStatus::Ok;
  }
  const int e = n < 0 ? errno : EAGAIN;
  if (e == EAGAIN || e == EWOULDBLOCK) {
    return hal::HalStatus::Timeout;
  }
  if (e == ENETDOWN) {
    if (state_ != hal::CanBusState::Down) {
      ++stats_.downEvents;
    }
    state_ = hal::CanBusState::Down;
    return fail(hal::HalStatus::IoError, e, "the interface went down");
  }
  return fail(hal::HalStatus::IoError, e, "receive failed");
}

void SocketCanPort::takeFrame(int i, hal::CanFrame& frame) {
  const can_frame& cf = rx_[i].cf;
  msghdr& msg = rxMsg_[i].msg_hdr;
  frame = hal::CanFrame{};
  frame.timestampUs = 0U;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      frame.timestampUs =
          static_cast<std::uint64_t>(ts.tv_sec) * 1000000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
    } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0U;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      stats_.rxDropped = drops;
    }
  }
  frame.error = (cf.can_id & CAN_ERR_FLAG) != 0U;
  frame.extended = (cf.can_id & CAN_EFF_FLAG) != 0U;
  frame.rtr = (cf.can_id & CAN_RTR_FLAG) != 0U;
  frame.id = cf.can_id & (frame.extended || frame.error ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.error) {
    frame.id = cf.can_id & CAN_ERR_MASK;
  }
  frame.dlc = cf.can_dlc > 8U ? 8U : cf.can_dlc;
  std::memcpy(frame.data.data(), cf.data, frame.dlc);
}

hal::HalStatus SocketCanPort::receive(hal::CanFrame& frame, std::uint32_t timeoutUs) {
  if (fd_ < 0) {
    return hal::HalStatus::NotStarted;
  }
  // bounded: a batch of short reads (CAN FD frames, not enabled here) is skipped, then one poll
  for (int attempt = 0; attempt < 2 * kRxBatch + 2; ++attempt) {
    if (rxNext_ >= rxCount_) {
      if (rxDrained_ && timeoutUs == 0U) {
        rxDrained_ = false;  // the queue was empty at the last call: no call to learn it again
        return hal::HalStatus::Timeout;
      }
      rxDrained_ = false;
      const hal::HalStatus s = fillBatch();
      if (s == hal::HalStatus::Timeout) {
        if (timeoutUs == 0U || attempt > 0) {
          return hal::HalStatus::Timeout;
        }
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, toPollMs(timeoutUs));
        if (r < 0 && errno != EINTR) {
          return fail(hal::HalStatus::IoError, errno, "poll failed");
        }
        if (r <= 0) {
          return hal::HalStatus::Timeout;
        }
        timeoutUs = 0U;  // woken: take what is there, wait no more
        continue;
      }
      if (s != hal::HalStatus::Ok) {
        return s;
      }
    }
    const int i = rxNext_++;
    if (rxMsg_[i].msg_len != sizeof rx_[i].cf) {
      continue;  // a CAN FD frame on an FD-enabled socket (not enabled here) or a short read
    }
    if (state_ == hal::CanBusState::Down) {
      state_ = hal::CanBusState::Active;  // frames flow again: the interface is back up
    }
    takeFrame(i, frame);
    ++stats_.rxFrames;
    if (frame.error) {
      onErrorFrame(frame);
    }
    return hal::HalStatus::Ok;
  }
  return hal::HalStatus::Timeout;
}

}  // namespace rwtacho::platform::linux_can
