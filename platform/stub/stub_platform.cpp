// platform/stub: links anywhere, does nothing.
#include "rwtacho/platform/platform.hpp"
#include "stub_backends.hpp"

namespace rwtacho::platform {

const char* name() { return "stub"; }

hal::TimeBase& timeBase() {
  static StubTimeBase tb;
  return tb;
}
hal::SamplingTick& samplingTick() {
  static StubSamplingTick t;
  return t;
}
hal::CanPort& canPort() {
  static StubCanPort c;
  return c;
}

}  // namespace rwtacho::platform
