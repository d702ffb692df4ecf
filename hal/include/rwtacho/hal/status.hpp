// HAL return convention, shared by every hal/ contract.
//
// Calls return a HalStatus. Non-blocking calls never wait; calls that take a timeout return
// Timeout when it expires. No HAL call allocates, throws or asserts on bad input: it returns
// InvalidArgument. A backend that cannot do something (platform/stub, or a feature the hardware
// lacks) returns NotSupported, so that everything links everywhere.
#pragma once

#include <cstdint>

namespace rwtacho::hal {

/// [[nodiscard]]: the result of every call returning a HalStatus must be looked at.
enum class [[nodiscard]] HalStatus : std::int8_t{
    Ok = 0,
    Timeout = 1,           ///< nothing happened before the timeout
    NotSupported = -1,     ///< this platform or device cannot do it
    InvalidArgument = -2,  ///< a parameter is out of range
    NotStarted = -3,       ///< start() was not called or failed
    Busy = -4,             ///< already started, or the device is in use
    IoError = -5,          ///< the device or OS reported an error (see the backend's errno)
};

inline const char* halStatusName(HalStatus s) {
  switch (s) {
    case HalStatus::Ok: return "ok";
    case HalStatus::Timeout: return "timeout";
    case HalStatus::NotSupported: return "not supported";
    case HalStatus::InvalidArgument: return "invalid argument";
    case HalStatus::NotStarted: return "not started";
    case HalStatus::Busy: return "busy";
    case HalStatus::IoError: return "I/O error";
  }
  return "unknown";
}

}  // namespace rwtacho::hal
