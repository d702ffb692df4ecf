// What the CAN nodes (rwtacho wheel, fsw, record) share: opening the bus with one clear error,
// a periodic timerfd on CLOCK_MONOTONIC, a stop flag set by SIGINT/SIGTERM, the monotonic clock.
#pragma once

#include <cstdint>
#include <string>

#include "rwtacho/platform/linux/socketcan_port.hpp"

namespace rwtacho::cli::can_node {

/// Opens `iface`; on failure prints "rwtacho CMD: error: ..." naming the interface and returns false.
bool openBus(const char* cmd, platform::linux_can::SocketCanPort& port, const std::string& iface);
/// A periodic timer descriptor (first expiry one period from now), or -1 with errno.
int periodicTimer(std::uint32_t periodUs);
/// Re-arms `fd` with a new period.
bool rearmTimer(int fd, std::uint32_t periodUs);
/// Expirations since the last read (0 if none).
std::uint64_t readTimer(int fd);
std::uint64_t monotonicUs();
/// CLOCK_REALTIME (the clock of the kernel's SO_TIMESTAMPNS receive timestamps), microseconds.
std::uint64_t realtimeUs();
/// CLOCK_REALTIME - CLOCK_MONOTONIC, us, from a realtime read bracketed by two monotonic reads;
/// false when the bracket took more than kOffsetBracketUs (the process was descheduled between
/// the reads: a VM stall of 10 ms there made the difference 10 ms too large).
inline constexpr std::uint64_t kOffsetBracketUs = 100U;
bool realtimeOffsetUs(std::uint64_t& out);
/// Installs SIGINT/SIGTERM handlers that set the flag stopRequested() reads.
/// CPU time this process used so far (getrusage: user + system), microseconds.
std::uint64_t cpuTimeUs();
void installStopHandlers();
bool stopRequested();

}  // namespace rwtacho::cli::can_node
