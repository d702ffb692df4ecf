// The HAL backends of the simulator: the flight core counting simulated edges through the same
// contracts as on an OBC, in simulated time (SimulatedBench) and in real time
// (RealTimeEdgeSource + the host platform's timer thread).
#include <gtest/gtest.h>
#include <vector>

#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/platform/platform.hpp"
#include "rwtacho/sim/flight_node.hpp"
#include "rwtacho/sim/sim_hal.hpp"
#include "sim_test_support.hpp"

namespace rwtacho {
namespace {

core::TachoConfig configFor(const sim::SimRequest& r) {
  core::TachoConfig cfg = core::defaultConfig();
  cfg.pulsesPerRev = static_cast<std::uint32_t>(r.setup.pulsesPerRev);
  cfg.samplePeriodUs = static_cast<std::uint32_t>(std::llround(r.setup.tsSec * 1e6));
  cfg.maxRpm = 10000U;
  return cfg;
}

/// Runs the flight node against a simulated bench for every sample of `r`; one telemetry record
/// per step (the first step only primes the task).
std::vector<core::TachoTelemetry> flyOnBench(const sim::SimRequest& r, sim::FlightNode& node,
                                             sim::SimulatedBench& bench, std::size_t steps) {
  EXPECT_EQ(bench.error(), "");
  bench.attachEdgeHook(node.edgeHook());
  EXPECT_EQ(node.attachTick(bench.samplingTick()), hal::HalStatus::Ok);
  EXPECT_EQ(bench.edgeInput().start(), hal::HalStatus::Ok);
  EXPECT_EQ(bench.samplingTick().start(configFor(r).samplePeriodUs), hal::HalStatus::Ok);
  std::vector<core::TachoTelemetry> tel;
  (void)node.run(bench.samplingTick(), steps, 0U, [&](const core::TachoTelemetry& t) { tel.push_back(t); });
  return tel;
}

sim::SimRequest busyWheel() {
  sim::SimRequest r = simtest::request(18, 0.1, 1234.5, 300, 4.0, 17);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});
  simtest::addEffect(r, "acceleration", {{"rate", "3"}, {"sine_amp", "40"}, {"sine_period", "7"}});
  simtest::addEffect(r, "missed_pulses", {{"p", "0.01"}});
  simtest::addEffect(r, "spurious_pulses", {{"rate", "2"}});
  simtest::addEffect(r, "clock_drift", {{"ppm", "150"}});
  return r;
}

TEST(SimFlightNode, CoreCountsEqualSimulatorCountsSampleForSample) {
  for (bool withEdgeEffects : {false, true}) {
    sim::SimRequest r = withEdgeEffects ? busyWheel() : simtest::request(18, 0.1, simtest::kRpm100Over3, 200);
    if (!withEdgeEffects) {
      simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}, {"pattern", "alternating"}});  // Table 11: 2,0,2,0
    }
    const sim::SimResult expected = simtest::run(r);
    sim::SimulatedBench bench(r);
    sim::FlightNode node(configFor(r));
    ASSERT_EQ(node.configError(), core::ConfigError::Ok);
    const auto tel = flyOnBench(r, node, bench, r.setup.samples + 1);
    ASSERT_EQ(tel.size(), r.setup.samples + 1);
    EXPECT_EQ(tel[0].status & core::status::kCountValid, 0U) << "the first tick primes the task";
    for (std::size_t n = 1; n <= r.setup.samples; ++n) {
      ASSERT_NE(tel[n].status & core::status::kCountValid, 0U) << n;
      ASSERT_EQ(static_cast<std::int64_t>(tel[n].count), expected.counts[n - 1]) << "sample " << n;
      ASSERT_EQ(tel[n].periods, 1U);
    }
    EXPECT_EQ(bench.ticksDone(), r.setup.samples + 1);
    EXPECT_EQ(static_cast<std::uint64_t>(node.edgesCounted()), bench.edgesDelivered());
  }
}

TEST(SimFlightNode, StalledTaskShowsAnOverrunAndLosesNoPulse) {
  const sim::SimRequest r = busyWheel();
  const sim::SimResult expected = simtest::run(r);
  sim::SimulatedBench bench(r);
  sim::FlightNode node(configFor(r));
  node.injectStall(50, 3);  // at step 50 the task reads the latch only 3 ticks later
  const auto tel = flyOnBench(r, node, bench, r.setup.samples + 1 - 3);
  ASSERT_EQ(tel.size(), r.setup.samples + 1 - 3);
  for (std::size_t step = 1; step < tel.size(); ++step) {
    const bool stalled = step == 50;
    const std::size_t n = step < 50 ? step : step + 3;  // the sample the step ends at
    if (step < 50) {
      ASSERT_EQ(static_cast<std::int64_t>(tel[step].count), expected.counts[n - 1]);
      ASSERT_EQ(tel[step].status & core::status::kOverrun, 0U);
      ASSERT_EQ(tel[step].overrunTicks, 0U);
    } else if (stalled) {
      EXPECT_NE(tel[step].status & core::status::kOverrun, 0U);
      EXPECT_EQ(tel[step].periods, 4U);
      EXPECT_EQ(tel[step].overrunTicks, 3U);
      // the latch holds the counter at its own tick: the late sample spans 4 periods exactly
      const std::int64_t spanned =
          expected.counts[49] + expected.counts[50] + expected.counts[51] + expected.counts[52];
      EXPECT_EQ(static_cast<std::int64_t>(tel[step].count), spanned);
    } else {
      ASSERT_EQ(static_cast<std::int64_t>(tel[step].count), expected.counts[n - 1]) << "step " << step;
      ASSERT_EQ(tel[step].overrunTicks, 3U) << "the slip counter keeps the total";
    }
  }
}

TEST(SimulatedBench, HalContractStatuses) {
  sim::SimulatedBench bench(simtest::request(18, 0.1, 100.0, 3));
  ASSERT_EQ(bench.error(), "");
  std::uint32_t seq = 0;
  EXPECT_EQ(bench.samplingTick().waitForTick(0, 0, seq), hal::HalStatus::NotStarted);
  EXPECT_EQ(bench.edgeInput().stop(), hal::HalStatus::NotStarted);
  EXPECT_EQ(bench.samplingTick().start(123), hal::HalStatus::InvalidArgument) << "the bench ticks at the run's Ts";
  EXPECT_EQ(bench.samplingTick().start(100000), hal::HalStatus::Ok);
  EXPECT_EQ(bench.samplingTick().start(100000), hal::HalStatus::Busy);
  EXPECT_EQ(bench.samplingTick().attach(nullptr, nullptr), hal::HalStatus::Busy);
  EXPECT_EQ(bench.edgeInput().start(), hal::HalStatus::Ok);
  EXPECT_EQ(bench.edgeInput().start(), hal::HalStatus::Busy);
  for (std::uint32_t i = 1; i <= 4; ++i) {  // ticks 0..3
    EXPECT_EQ(bench.samplingTick().waitForTick(seq, 0, seq), hal::HalStatus::Ok);
    EXPECT_EQ(seq, i);
  }
  EXPECT_EQ(bench.samplingTick().waitForTick(seq, 0, seq), hal::HalStatus::Timeout) << "the run is over";
  EXPECT_EQ(bench.edgeInput().stop(), hal::HalStatus::Ok);
  EXPECT_EQ(bench.samplingTick().stop(), hal::HalStatus::Ok);
}

TEST(SimulatedBench, PlanningErrorRefusesToStart) {
  sim::SimulatedBench bench(simtest::request(0, 0.1, 100.0, 3));
  EXPECT_NE(bench.error().find("--pulses-per-rev"), std::string::npos);
  EXPECT_EQ(bench.edgeInput().start(), hal::HalStatus::IoError);
  EXPECT_EQ(bench.samplingTick().start(100000), hal::HalStatus::IoError);
}

TEST(SimulatedBench, StoppedEdgeInputDeliversNothing) {
  const sim::SimRequest r = simtest::request(18, 0.1, 600.0, 5);
  sim::SimulatedBench bench(r);
  sim::FlightNode node(configFor(r));
  bench.attachEdgeHook(node.edgeHook());
  ASSERT_EQ(node.attachTick(bench.samplingTick()), hal::HalStatus::Ok);
  ASSERT_EQ(bench.samplingTick().start(100000), hal::HalStatus::Ok);  // edge input never started
  std::vector<core::TachoTelemetry> tel;
  (void)node.run(bench.samplingTick(), 6, 0U, [&](const core::TachoTelemetry& t) { tel.push_back(t); });
  ASSERT_EQ(tel.size(), 6U);
  EXPECT_EQ(node.edgesCounted(), 0U);
  EXPECT_EQ(bench.edgesDelivered(), 0U);
}

// Real time: a thread plays the simulated edges at their wall-clock times into the counter's
// ISR entry while the host timer thread ticks. Timing on a shared host is not deterministic, so
// the assertions are the ones that hold whatever the scheduling: every delivered edge is
// counted, and the counts add up and stay physically possible.
TEST(SimRealTimeEdgeSource, EveryDeliveredEdgeIsCountedInAShortRun) {
  const sim::SimRequest r = simtest::request(18, 0.05, 600.0, 20);  // 1 s of 180 edges/s
  sim::RealTimeEdgeSource source(r);
  ASSERT_EQ(source.error(), "");
  EXPECT_FALSE(source.caps().hasCaptureTimer);
  const core::TachoConfig cfg = configFor(r);
  sim::FlightNode node(cfg);
  ASSERT_EQ(node.configError(), core::ConfigError::Ok);
  source.attachEdgeHook(node.edgeHook());
  hal::SamplingTick& tick = rwtacho::platform::samplingTick();
  ASSERT_EQ(node.attachTick(tick), hal::HalStatus::Ok);
  ASSERT_EQ(tick.start(cfg.samplePeriodUs), hal::HalStatus::Ok);
  ASSERT_EQ(source.start(), hal::HalStatus::Ok);
  EXPECT_EQ(source.start(), hal::HalStatus::Busy);
  std::vector<core::TachoTelemetry> tel;
  (void)node.run(tick, 16, 1'000'000U, [&](const core::TachoTelemetry& t) { tel.push_back(t); });  // ~0.8 s
  EXPECT_EQ(source.stop(), hal::HalStatus::Ok);
  EXPECT_EQ(tick.stop(), hal::HalStatus::Ok);
  EXPECT_EQ(source.stop(), hal::HalStatus::NotStarted);

  EXPECT_EQ(static_cast<std::uint64_t>(node.edgesCounted()), source.delivered())
      << "an edge was lost between source and counter";
  EXPECT_GT(source.delivered(), 0U);
  // the whole run holds 1 s of edges plus the one-period warm-up before t = 0
  EXPECT_LE(source.delivered(), 180U + 9U + 1U);
  std::uint64_t counted = 0;
  for (const core::TachoTelemetry& t : tel) {
    if ((t.status & core::status::kCountValid) != 0U) {
      counted += t.count;
      EXPECT_LE(t.count, 190U) << "more edges in one sample than the whole run holds";
      EXPECT_GE(t.periods, 1U);
    }
  }
  EXPECT_LE(counted, source.delivered());
}

TEST(SimRealTimeEdgeSource, PlanningErrorRefusesToStart) {
  sim::RealTimeEdgeSource source(simtest::request(18, -1.0, 600.0, 20));
  EXPECT_NE(source.error().find("--ts"), std::string::npos);
  EXPECT_EQ(source.start(), hal::HalStatus::IoError);
}

}  // namespace
}  // namespace rwtacho
