// What every platform folder provides (platform/<name>/, selected by RWTACHO_PLATFORM).
// Each accessor returns a statically allocated backend (no heap); a platform that lacks a
// device returns a backend whose calls answer HalStatus::NotSupported.
#pragma once

#include "rwtacho/hal/can_port.hpp"
#include "rwtacho/hal/sampling_tick.hpp"
#include "rwtacho/hal/time_base.hpp"

namespace rwtacho::platform {

/// Name of the selected platform ("host", "stub", ...).
const char* name();
hal::TimeBase& timeBase();
hal::SamplingTick& samplingTick();
hal::CanPort& canPort();

}  // namespace rwtacho::platform
