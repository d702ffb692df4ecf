#include "rwtacho/sim/sim_hal.hpp"

#include <chrono>
#include <cmath>

namespace rwtacho::sim {

class SimulatedBench::Edges final : public hal::EdgeInputControl {
 public:
  explicit Edges(SimulatedBench& b) : b_(b) {}
  hal::HalStatus start() override {
    if (b_.edgesOn_) {
      return hal::HalStatus::Busy;
    }
    if (!b_.error_.empty()) {
      return hal::HalStatus::IoError;
    }
    b_.edgesOn_ = true;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus stop() override {
    if (!b_.edgesOn_) {
      return hal::HalStatus::NotStarted;
    }
    b_.edgesOn_ = false;
    return hal::HalStatus::Ok;
  }
  hal::EdgeInputCaps caps() const override { return hal::EdgeInputCaps{false, 0U, 0U}; }

 private:
  SimulatedBench& b_;
};

class SimulatedBench::Tick final : public hal::SamplingTick {
 public:
  explicit Tick(SimulatedBench& b) : b_(b) {}
  hal::HalStatus attach(hal::TickHandler handler, void* context) override {
    if (b_.tickOn_) {
      return hal::HalStatus::Busy;
    }
    b_.tickHandler_ = handler;
    b_.tickContext_ = context;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus start(std::uint32_t periodUs) override {
    if (b_.tickOn_) {
      return hal::HalStatus::Busy;
    }
    if (!b_.error_.empty()) {
      return hal::HalStatus::IoError;
    }
    // The simulated OBC timer runs at the run's Ts (its errors are the sample-clock effects).
    const double ts = b_.req_.setup.tsSec;
    if (periodUs == 0U || std::fabs(periodUs * 1e-6 - ts) > 0.5e-6) {
      return hal::HalStatus::InvalidArgument;
    }
    b_.tickOn_ = true;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus stop() override {
    if (!b_.tickOn_) {
      return hal::HalStatus::NotStarted;
    }
    b_.tickOn_ = false;
    return hal::HalStatus::Ok;
  }
  hal::HalStatus waitForTick(std::uint32_t, std::uint32_t, std::uint32_t& seq) override {
    if (!b_.tickOn_) {
      return hal::HalStatus::NotStarted;
    }
    return b_.advanceToNextTick(seq);
  }

 private:
  SimulatedBench& b_;
};

SimulatedBench::SimulatedBench(const SimRequest& req) : req_(req) {
  error_ = sim::plan(req_, plan_);
  if (error_.empty()) {
    stream_ = std::make_unique<EdgeStream>(req_, plan_);
  }
  edgesIf_ = std::make_unique<Edges>(*this);
  tickIf_ = std::make_unique<Tick>(*this);
}

SimulatedBench::~SimulatedBench() = default;

hal::EdgeInputControl& SimulatedBench::edgeInput() { return *edgesIf_; }
hal::SamplingTick& SimulatedBench::samplingTick() { return *tickIf_; }

hal::HalStatus SimulatedBench::advanceToNextTick(std::uint32_t& seq) {
  if (nextTick_ >= plan_.sampleTimes.size()) {
    return hal::HalStatus::Timeout;  // the run is over: no further tick will come
  }
  const double tau = plan_.sampleTimes[nextTick_];
  stream_->emitUntil(tau, [this](const effects::Edge&) {
    if (edgesOn_ && hook_.fn != nullptr) {
      hook_.fn(hook_.context);  // the edge ISR
      ++edges_;
    }
  });
  if (tickHandler_ != nullptr) {
    tickHandler_(tickContext_);  // the tick ISR
  }
  ++nextTick_;
  seq = static_cast<std::uint32_t>(nextTick_);
  return hal::HalStatus::Ok;
}

// ------------------------------------------------------------------------------------------------

RealTimeEdgeSource::RealTimeEdgeSource(const SimRequest& req) : req_(req) { error_ = sim::plan(req_, plan_); }

RealTimeEdgeSource::~RealTimeEdgeSource() { (void)stop(); }

hal::HalStatus RealTimeEdgeSource::start() {
  if (!error_.empty()) {
    return hal::HalStatus::IoError;
  }
  if (running_.exchange(true)) {
    return hal::HalStatus::Busy;
  }
  thread_ = std::thread([this] { run(); });
  return hal::HalStatus::Ok;
}

hal::HalStatus RealTimeEdgeSource::stop() {
  if (!running_.exchange(false)) {
    return hal::HalStatus::NotStarted;
  }
  if (thread_.joinable()) {
    thread_.join();
  }
  return hal::HalStatus::Ok;
}

void RealTimeEdgeSource::run() {
  EdgeStream stream(req_, plan_);
  const auto t0 = std::chrono::steady_clock::now();
  const double end = plan_.sampleTimes.back();
  while (running_.load(std::memory_order_acquire)) {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stream.emitUntil(std::min(now, end), [this](const effects::Edge&) {
      if (hook_.fn != nullptr) {
        hook_.fn(hook_.context);
      }
      delivered_.fetch_add(1, std::memory_order_acq_rel);
    });
    if (now >= end) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace rwtacho::sim
