// Reconfiguration (issue 8, item 3): a rejected configure() leaves the running configuration in
// force and says so (F Prime parameter convention); a successful one keeps the fault latch and
// every fault counter (history resets only by command).
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "edge_timeline.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "tacho_drive.hpp"

using rwtacho::core::ConfigError;
using rwtacho::core::SpeedTask;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoTelemetry;
using rwtacho::testing::EdgeTimeline;
using rwtacho::testing::Fault;
using rwtacho::testing::hasBit;
using rwtacho::testing::TachoDrive;
namespace status = rwtacho::core::status;

namespace {
struct Latched {
  SpeedTask<> task;
  EdgeTimeline wheel{18U, nullptr, 7, EdgeTimeline::rateOfRpm(1000)};
  TachoDrive drive{task, wheel, 100'000U};
  Latched() {
    TachoConfig c = rwtacho::core::defaultConfig();
    c.maxAccelRpmPerSec = 0U;
    LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
    for (int n = 0; n < 30; ++n) {
      (void)drive.tick();
    }
    drive.fault = Fault::DoubledEdges;
    for (int n = 0; n < 5; ++n) {
      (void)drive.tick();
    }
    CHECK_TRUE(hasBit(task.telemetry(), status::kFaultLatched));
  }
};
}  // namespace

TEST_GROUP(Reconfigure){};

// Before issue 8: the rejected theta_e of 20 deg stopped the task: kNotConfigured, count 0, speed 0.
TEST(Reconfigure, RejectedConfigurationKeepsTheRunningOne) {
  Latched k;
  const std::uint32_t high = k.task.telemetry().violationsHigh;
  TachoConfig bad = k.task.config();
  bad.thetaEMilliDeg = 20'000U;  // = 360/P
  CHECK_TRUE(k.task.configure(bad) == ConfigError::ThetaEOutOfRange);
  const TachoTelemetry& r = k.task.telemetry();
  CHECK_TRUE(hasBit(r, status::kConfigRejected));
  CHECK_FALSE(hasBit(r, status::kNotConfigured));
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(ConfigError::ThetaEOutOfRange), r.lastConfigError);
  UNSIGNED_LONGS_EQUAL(1'000U, k.task.config().thetaEMilliDeg);
  const TachoTelemetry& t = k.drive.tick();  // still counting, still latched, still flagging
  CHECK_FALSE(hasBit(t, status::kNotConfigured));
  CHECK_TRUE(hasBit(t, status::kCountValid));
  CHECK_TRUE(hasBit(t, status::kConfigRejected));
  CHECK_TRUE(hasBit(t, status::kFaultLatched));
  CHECK_TRUE(t.count >= 59U && t.count <= 61U);
  CHECK_TRUE(t.speedRpmQ16 > 1900 * 65536);
  UNSIGNED_LONGS_EQUAL(high + 1U, t.violationsHigh);
}

TEST(Reconfigure, RejectedFirstConfigurationReportsNotConfigured) {
  SpeedTask<> task;
  TachoConfig bad = rwtacho::core::defaultConfig();
  bad.windowSamples = 0U;
  CHECK_TRUE(task.configure(bad) == ConfigError::WindowOutOfRange);
  CHECK_TRUE(hasBit(task.step(rwtacho::core::TickSample{1U, 0U, true}), status::kNotConfigured));
  CHECK_TRUE(hasBit(task.telemetry(), status::kConfigRejected));
}

// Before: a successful reconfiguration wiped the latch and the counters.
TEST(Reconfigure, SuccessfulReconfigurationKeepsTheFaultHistory) {
  Latched k;
  const TachoTelemetry before = k.task.telemetry();
  CHECK_TRUE(before.violationsHigh >= 5U);
  TachoConfig c = k.task.config();
  c.windowSamples = 9U;
  CHECK_TRUE(k.task.configure(c) == ConfigError::Ok);
  const TachoTelemetry& t = k.task.telemetry();
  CHECK_TRUE(hasBit(t, status::kFaultLatched));
  CHECK_FALSE(hasBit(t, status::kConfigRejected));
  UNSIGNED_LONGS_EQUAL(0U, t.lastConfigError);
  UNSIGNED_LONGS_EQUAL(before.violationsHigh, t.violationsHigh);
  UNSIGNED_LONGS_EQUAL(before.maxConsecutiveViolations, t.maxConsecutiveViolations);
  CHECK_TRUE(hasBit(k.drive.tick(), status::kFaultLatched));  // primes again, still latched
  k.task.clearFault();
  k.task.resetFaultHistory();
  UNSIGNED_LONGS_EQUAL(0U, k.task.telemetry().violationsHigh);
  UNSIGNED_LONGS_EQUAL(0U, k.task.telemetry().maxConsecutiveViolations);
  CHECK_FALSE(hasBit(k.task.telemetry(), status::kFaultLatched));
}
