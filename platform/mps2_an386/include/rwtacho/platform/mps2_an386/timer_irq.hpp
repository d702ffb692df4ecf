// A CMSDK timer with the NVIC line of its interrupt, as the sampling tick and the edge replay
// own them: stopping one masks the line, stops the counter and marks the driver not running.
#pragma once

#include <cstdint>

#include "rwtacho/hal/status.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_timer.hpp"
#include "rwtacho/platform/mps2_an386/nvic.hpp"

namespace rwtacho::platform::mps2 {

struct TimerIrq {
  CmsdkTimer timer;
  std::uint32_t irq;

  /// The drivers' stop(): NotStarted (nothing touched) unless `running`; else the line masked
  /// first (no interrupt of the stopping timer after this), the timer stopped, `running` false.
  hal::HalStatus stop(bool& running) const {
    if (!running) {
      return hal::HalStatus::NotStarted;
    }
    nvicDisable(irq);
    timer.stop();
    running = false;
    return hal::HalStatus::Ok;
  }
};

}  // namespace rwtacho::platform::mps2
