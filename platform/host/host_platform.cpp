// platform/host: a Linux/POSIX host. Monotonic clock from clock_gettime, a sampling tick from a
// thread sleeping on absolute deadlines (clock_nanosleep, so periods do not accumulate drift).
// CAN is not available on this host kernel: the CAN port is the stub until the SocketCAN
// backend lands (../shared/ROADMAP.md).
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <time.h>

#include "../stub/stub_backends.hpp"
#include "rwtacho/platform/platform.hpp"

namespace rwtacho::platform {

namespace {

/// deadline += periodUs without overflowing a 32-bit `long` tv_nsec (periodUs * 1000 does above
/// 2.1 s): whole seconds go to tv_sec, the remainder (< 1e9 ns) to tv_nsec.
void advanceDeadline(timespec& t, std::uint32_t periodUs) {
  t.tv_sec += static_cast<time_t>(periodUs / 1'000'000U);
  t.tv_nsec += static_cast<long>((periodUs % 1'000'000U) * 1000U);
  if (t.tv_nsec >= 1'000'000'000L) {
    t.tv_nsec -= 1'000'000'000L;
    ++t.tv_sec;
  }
}

std::uint64_t monotonicUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

class HostTimeBase final : public hal::TimeBase {
 public:
  std::uint64_t nowUs() const override { return monotonicUs(); }
  std::uint32_t resolutionNs() const override {
    timespec res{};
    clock_getres(CLOCK_MONOTONIC, &res);
    return static_cast<std::uint32_t>(res.tv_nsec < 1000 ? 1000 : res.tv_nsec);
  }
};

/// A thread that ticks every period on absolute deadlines and wakes waiters.
class HostSamplingTick final : public hal::SamplingTick {
 public:
  ~HostSamplingTick() { (void)stop(); }

  hal::HalStatus attach(hal::TickHandler handler, void* context) override {
    std::lock_guard<std::mutex> lock(m_);
    if (running_) {
      return hal::HalStatus::Busy;
    }
    handler_ = handler;
    context_ = context;
    return hal::HalStatus::Ok;
  }

  /// Shortest period a thread tick is accepted for: the flight core's shortest Ts (1 ms). A
  /// sleeping thread at 100 us would be all latency.
  static constexpr std::uint32_t kMinPeriodUs = 1'000U;

  hal::HalStatus start(std::uint32_t periodUs) override {
    if (periodUs < kMinPeriodUs) {
      return hal::HalStatus::InvalidArgument;
    }
    std::lock_guard<std::mutex> lock(m_);
    if (running_) {
      return hal::HalStatus::Busy;
    }
    running_ = true;
    periodUs_ = periodUs;
    thread_ = std::thread([this] { run(); });
    return hal::HalStatus::Ok;
  }

  hal::HalStatus stop() override {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (!running_) {
        return hal::HalStatus::NotStarted;
      }
      running_ = false;
    }
    cv_.notify_all();
    if (thread_.joinable()) {
      thread_.join();
    }
    return hal::HalStatus::Ok;
  }

  hal::HalStatus waitForTick(std::uint32_t lastSeenSeq, std::uint32_t timeoutUs, std::uint32_t& seq) override {
    std::unique_lock<std::mutex> lock(m_);
    if (!running_) {
      return hal::HalStatus::NotStarted;
    }
    const bool got =
        cv_.wait_for(lock, std::chrono::microseconds(timeoutUs), [&] { return seq_ != lastSeenSeq || !running_; });
    if (!got || seq_ == lastSeenSeq) {
      return running_ ? hal::HalStatus::Timeout : hal::HalStatus::NotStarted;
    }
    seq = seq_;
    return hal::HalStatus::Ok;
  }

 private:
  void run() {
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (;;) {
      advanceDeadline(next, periodUs_);
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      {
        std::lock_guard<std::mutex> lock(m_);
        if (!running_) {
          return;
        }
        if (handler_ != nullptr) {
          handler_(context_);  // the "tick ISR": latch the counter at the tick instant
        }
        ++seq_;
      }
      cv_.notify_all();
    }
  }

  std::mutex m_;
  std::condition_variable cv_;
  std::thread thread_;
  bool running_ = false;
  std::uint32_t periodUs_ = 0U;
  std::uint32_t seq_ = 0U;
  hal::TickHandler handler_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace

const char* name() { return "host"; }

hal::TimeBase& timeBase() {
  static HostTimeBase tb;
  return tb;
}
hal::SamplingTick& samplingTick() {
  static HostSamplingTick t;
  return t;
}
hal::CanPort& canPort() {
  static StubCanPort c;
  return c;
}

}  // namespace rwtacho::platform
