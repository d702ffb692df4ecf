// The stress interrupt's own record of what it did (preempt_stress): plain volatile words written
// only by the interrupt, kept apart from the core's sync code, so the task can check every value
// the core hands it against an account the core never touched.
#pragma once

#include <cstdint>

namespace rwtacho::stress {

/// Tick totals kept: the task checks a snapshot only while its tick is among the last kRing.
inline constexpr std::uint32_t kRing = 1024U;
/// Edges per tick, and the capture value of edge e (e * kCaptureStep: the pair's invariant).
inline constexpr std::uint32_t kEdgesPerTick = 8U;
inline constexpr std::uint32_t kCaptureStep = 7U;
/// Interrupt-PC histogram: one bit per halfword of the first 64 KiB of flash (the image's code).
inline constexpr std::uint32_t kPcWords = 65536U / 2U / 32U;

struct Tally {
  volatile std::uint32_t interrupts;         ///< stress interrupts taken
  volatile std::uint32_t edges;              ///< ISR_onEdgeCaptured calls
  volatile std::uint32_t ticks;              ///< ISR_onTick calls
  volatile std::uint32_t tickTotal[kRing];   ///< edges at tick t: tickTotal[t % kRing]
  volatile std::uint32_t inRead;             ///< set by the task around its snapshot reads
  volatile std::uint32_t inStep;             ///< set by the task around SpeedTask::step
  volatile std::uint32_t readsPreempted;     ///< interrupts that landed inside a read
  volatile std::uint32_t stepsPreempted;     ///< interrupts that landed inside a step
  volatile std::uint32_t pcOutside;          ///< interrupted PCs beyond the histogram
  volatile std::uint32_t readPcs[kPcWords];  ///< distinct PCs interrupted inside a read
  volatile std::uint32_t stepPcs[kPcWords];  ///< distinct PCs interrupted inside a step
};

Tally& tally();

}  // namespace rwtacho::stress
