// platform/mps2_an386: the board's backends behind platform.hpp, and its bring-up. No CAN
// controller on the AN386 image: canPort() answers NotSupported (the stub backend).
#include "rwtacho/platform/mps2_an386/board_init.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_uart.hpp"
#include "rwtacho/platform/mps2_an386/sampling_tick.hpp"
#include "rwtacho/platform/mps2_an386/time_base.hpp"
#include "rwtacho/platform/platform.hpp"
#include "stub_backends.hpp"

namespace rwtacho::platform {

namespace {
StubCanPort gCanPort;  // namespace scope, constant-initialised: no guard, no atexit
}  // namespace

const char* name() { return "mps2_an386"; }
hal::TimeBase& timeBase() { return mps2::timeBase(); }
hal::SamplingTick& samplingTick() { return mps2::samplingTick(); }
hal::CanPort& canPort() { return gCanPort; }

namespace mps2 {
void boardInit() {
  timeBase().start();
  uart0().start();
}
}  // namespace mps2

}  // namespace rwtacho::platform
