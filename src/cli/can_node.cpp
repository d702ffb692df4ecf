// CAN node plumbing (can_node.hpp).
#include "can_node.hpp"

#include <csignal>
#include <cstdio>
#include <ctime>
#include <sys/resource.h>
#include <sys/timerfd.h>
#include <unistd.h>

namespace rwtacho::cli::can_node {
namespace {
volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }
}  // namespace

bool openBus(const char* cmd, platform::linux_can::SocketCanPort& port, const std::string& iface) {
  if (port.open(iface.c_str()) == hal::HalStatus::Ok) {
    return true;
  }
  std::fprintf(stderr, "rwtacho %s: error: %s\n", cmd, port.errorText());
  return false;
}

int periodicTimer(std::uint32_t periodUs) {
  const int fd = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (fd >= 0 && !rearmTimer(fd, periodUs)) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool rearmTimer(int fd, std::uint32_t periodUs) {
  itimerspec its{};
  its.it_interval.tv_sec = static_cast<time_t>(periodUs / 1000000U);
  its.it_interval.tv_nsec = static_cast<long>(periodUs % 1000000U) * 1000L;
  its.it_value = its.it_interval;
  return ::timerfd_settime(fd, 0, &its, nullptr) == 0;
}

std::uint64_t readTimer(int fd) {
  std::uint64_t n = 0;
  return ::read(fd, &n, sizeof n) == static_cast<ssize_t>(sizeof n) ? n : 0U;
}

std::uint64_t monotonicUs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

bool realtimeOffsetUs(std::uint64_t& out) {
  const std::uint64_t before = monotonicUs();
  const std::uint64_t real = realtimeUs();
  const std::uint64_t after = monotonicUs();
  if (after - before > kOffsetBracketUs || real < after) {
    return false;
  }
  out = real - (before + (after - before) / 2U);
  return true;
}

std::uint64_t realtimeUs() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

std::uint64_t cpuTimeUs() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) {
    return 0U;
  }
  const auto us = [](const timeval& t) {
    return static_cast<std::uint64_t>(t.tv_sec) * 1000000U + static_cast<std::uint64_t>(t.tv_usec);
  };
  return us(u.ru_utime) + us(u.ru_stime);
}

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

bool stopRequested() { return gStop != 0; }

}  // namespace rwtacho::cli::can_node
