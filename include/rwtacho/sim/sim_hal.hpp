// HAL backends that put the simulated wheel behind the same contracts as the hardware
// (hal/edge_input.hpp, hal/sampling_tick.hpp), so the flight loop that runs on an OBC runs here
// unchanged:
//
//   SimulatedBench      simulated time, deterministic, no sleeping: waitForTick() advances the
//                       wheel to the next sampling instant, calling the edge hook for every edge
//                       on the way and then the tick handler ("ISR" context, in order).
//   RealTimeEdgeSource  real time: a thread plays the simulated edges at their wall-clock times
//                       into the edge hook; pair it with platform::samplingTick() (a host timer
//                       thread) for the ticks.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "rwtacho/hal/edge_input.hpp"
#include "rwtacho/hal/sampling_tick.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::sim {

/// The edge "interrupt" of a simulated line: a plain function and its context, called in ISR
/// context for every edge. edgeHookFor(counter) binds core::PulseCounter::ISR_onEdge.
struct EdgeHook {
  void (*fn)(void* context) = nullptr;
  void* context = nullptr;
};

template <typename Counter>
EdgeHook edgeHookFor(Counter& counter) {
  return EdgeHook{[](void* c) { static_cast<Counter*>(c)->ISR_onEdge(); }, &counter};
}

class SimulatedBench {
 public:
  /// Plans the run (returns the planning error through error()).
  explicit SimulatedBench(const SimRequest& req);
  ~SimulatedBench();
  const std::string& error() const { return error_; }
  const RunPlan& plan() const { return plan_; }

  void attachEdgeHook(EdgeHook hook) { hook_ = hook; }
  hal::EdgeInputControl& edgeInput();
  hal::SamplingTick& samplingTick();
  /// Sampling instants passed so far (0 before the first waitForTick).
  std::size_t ticksDone() const { return nextTick_; }
  std::uint64_t edgesDelivered() const { return edges_; }

 private:
  class Edges;
  class Tick;
  friend class Edges;
  friend class Tick;
  hal::HalStatus advanceToNextTick(std::uint32_t& seq);

  SimRequest req_;
  RunPlan plan_;
  std::string error_;
  std::unique_ptr<EdgeStream> stream_;
  std::unique_ptr<Edges> edgesIf_;
  std::unique_ptr<Tick> tickIf_;
  EdgeHook hook_{};
  hal::TickHandler tickHandler_ = nullptr;
  void* tickContext_ = nullptr;
  bool edgesOn_ = false;
  bool tickOn_ = false;
  std::size_t nextTick_ = 0;
  std::uint64_t edges_ = 0;
};

class RealTimeEdgeSource final : public hal::EdgeInputControl {
 public:
  /// `req` describes the wheel; its sample count bounds how long the source plays.
  explicit RealTimeEdgeSource(const SimRequest& req);
  ~RealTimeEdgeSource();
  const std::string& error() const { return error_; }
  void attachEdgeHook(EdgeHook hook) { hook_ = hook; }

  hal::HalStatus start() override;
  hal::HalStatus stop() override;
  hal::EdgeInputCaps caps() const override { return hal::EdgeInputCaps{false, 0U, 0U}; }
  /// Edges delivered to the hook so far.
  std::uint64_t delivered() const { return delivered_.load(std::memory_order_acquire); }

 private:
  void run();
  SimRequest req_;
  RunPlan plan_;
  std::string error_;
  EdgeHook hook_{};
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> delivered_{0};
};

}  // namespace rwtacho::sim
