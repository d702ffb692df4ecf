// The tacho firmware demo on the MPS2-AN386 (emulated Cortex-M4): the edge interrupt counts the
// replayed wheel's pulses, the timer interrupt latches the count every Ts, and the sampling task
// (this loop) steps the speed estimator and the error-bound monitor and prints each sample's
// telemetry on UART 0. After kDemoSamples samples it prints a summary and returns (under QEMU
// the runtime's semihosting exit ends the run with main's status).
// Build-time configuration (firmware/tacho_demo/CMakeLists.txt): RWTACHO_DEMO_IDEAL (monitor
// configured for an ideal tacho, theta_e 0), RWTACHO_DEMO_THETA_E_MDEG, RWTACHO_DEMO_SAMPLES.
#include <cstdint>

#include "channel.hpp"
#include "rwtacho/platform/mps2_an386/board_init.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_uart.hpp"
#include "rwtacho/platform/mps2_an386/edge_replay.hpp"
#include "rwtacho/platform/mps2_an386/sampling_tick.hpp"
#include "telemetry_text.hpp"
#include "wheel_edges.hpp"

namespace {

using rwtacho::core::ConfigError;
using rwtacho::core::TachoConfig;
using rwtacho::demo::TextLine;
namespace mps2 = rwtacho::platform::mps2;

constexpr std::uint32_t kDemoSamples = RWTACHO_DEMO_SAMPLES;
constexpr bool kIdealMonitor = RWTACHO_DEMO_IDEAL != 0;

enum ExitStatus : int { kOk = 0, kConfigFailed = 3, kStartFailed = 4, kTickTimeout = 5, kUartFailed = 6 };

bool send(const TextLine& line) {
  return !line.truncated() && mps2::uart0().write(line.data(), line.size()) == rwtacho::hal::HalStatus::Ok;
}

TachoConfig demoConfig() {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.tachoModel = kIdealMonitor ? rwtacho::core::TachoModel::Ideal : rwtacho::core::TachoModel::Nonuniform;
  c.thetaEMilliDeg = kIdealMonitor ? 0U : RWTACHO_DEMO_THETA_E_MDEG;
  // the demo wheel holds its speed: a small acceleration allowance keeps the band tight enough
  // for a misplaced pulse to show when the monitor assumes an ideal tacho
  c.maxAccelRpmPerSec = 1U;
  return c;
}

}  // namespace

int main() {
  mps2::boardInit();
  rwtacho::core::SpeedTask<>& task = rwtacho::demo::task();
  const TachoConfig cfg = demoConfig();
  const ConfigError configured = task.configure(cfg);
  TextLine head;
  head.text("RWTACHO demo board=mps2_an386 ").field("ideal", kIdealMonitor ? 1U : 0U);
  head.field("theta_e_mdeg", cfg.thetaEMilliDeg).field("P", cfg.pulsesPerRev).field("Ts_us", cfg.samplePeriodUs);
  head.field("window", cfg.windowSamples).field("samples", kDemoSamples).text("\n");
  if (!send(head)) {
    return kUartFailed;
  }
  if (configured != ConfigError::Ok) {
    TextLine err;
    (void)send(err.text("CONFIG_ERROR ").text(rwtacho::core::configErrorName(configured)).text("\n"));
    return kConfigFailed;
  }

  mps2::Mps2EdgeReplay& edges = mps2::edgeReplay();
  mps2::Mps2SamplingTick& tick = mps2::samplingTick();
  if (edges.load(rwtacho::demo::kWheelEdgeCycles, rwtacho::demo::kWheelEdgeCount) != rwtacho::hal::HalStatus::Ok ||
      edges.start() != rwtacho::hal::HalStatus::Ok || tick.start(cfg.samplePeriodUs) != rwtacho::hal::HalStatus::Ok) {
    return kStartFailed;
  }
  TextLine start;
  if (!send(start.text("START ")
                .field("edge_origin", edges.origin())
                .field("tick_start", tick.startCycles())
                .text("\n"))) {
    return kUartFailed;
  }

  std::uint32_t seen = 0U;
  for (std::uint32_t i = 0U; i < kDemoSamples; ++i) {
    std::uint32_t seq = 0U;
    if (tick.waitForTick(seen, 2U * cfg.samplePeriodUs, seq) != rwtacho::hal::HalStatus::Ok) {
      TextLine err;
      (void)send(err.text("TIMEOUT ").field("sample", i).text("\n"));
      return kTickTimeout;
    }
    seen = seq;
    if (!send(rwtacho::demo::sampleLine(task.step(rwtacho::demo::latch().read())))) {
      return kUartFailed;
    }
  }
  (void)tick.stop();
  (void)edges.stop();
  const rwtacho::core::TachoTelemetry& t = task.telemetry();
  TextLine end;
  end.text("END ").field("samples", kDemoSamples).field("edges", edges.fired()).field("late_edges", edges.late());
  end.field("violations_low", t.violationsLow).field("violations_high", t.violationsHigh).text("\n");
  return send(end) ? kOk : kUartFailed;
}
