// platform/stub: links anywhere, does nothing.
//
// The backends are namespace-scope statics, constant-initialised: a function-local static would
// need a guard variable and, with a non-trivial destructor, an __aeabi_atexit registration with
// __dso_handle, which a bare-metal flight image must not have (tests/checks: cross_build.sh).
#include "rwtacho/platform/platform.hpp"
#include "stub_backends.hpp"

namespace rwtacho::platform {

namespace {
StubTimeBase gTimeBase;
StubSamplingTick gSamplingTick;
StubCanPort gCanPort;
}  // namespace

const char* name() { return "stub"; }

hal::TimeBase& timeBase() { return gTimeBase; }
hal::SamplingTick& samplingTick() { return gSamplingTick; }
hal::CanPort& canPort() { return gCanPort; }

}  // namespace rwtacho::platform
