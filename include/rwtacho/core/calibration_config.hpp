// Compile-time capacities of the capture-timer estimators (T, M/T, calibrated): the edge ring,
// the edge history, the learned pulse table, and their arithmetic limits, each static_asserted
// (the style of config.hpp; kept apart so the count-path capacities stay where they are).
#pragma once

#include <cstdint>

#include "rwtacho/core/config.hpp"

namespace rwtacho::core::calcfg {

/// Edges the ISR can queue for the task between two steps (power of two: index masking, no
/// division in the ISR). 512 edges x 8 B = 4 KiB; enough for one period at 6000 rpm, P 30,
/// Ts 0.125 s (375 edges). More edges than this in one period are dropped and counted.
inline constexpr std::uint32_t kEdgeRingCapacity = 512U;
static_assert((kEdgeRingCapacity & (kEdgeRingCapacity - 1U)) == 0U, "edge ring capacity must be a power of two");

/// Pulses per revolution the learned table holds (the model's proven range).
inline constexpr std::uint32_t kMaxPulses = cfg::kMaxPulsesPerRev;

/// Edge history for learning: three revolutions and one edge (three revolution times: the
/// acceleration correction and its check). 1024 x 16 B = 16 KiB at the largest P.
inline constexpr std::uint32_t kEdgeHistory = 1024U;
static_assert((kEdgeHistory & (kEdgeHistory - 1U)) == 0U, "edge history must be a power of two");
static_assert(kEdgeHistory >= 3U * kMaxPulses + 1U, "edge history must hold three revolutions and one edge");

/// Window of the M/T and calibrated estimators, in samples (as the moving average's).
inline constexpr std::uint16_t kMaxWindow = cfg::kMaxWindow;

/// Capture timer: 16..32 bits, 1 kHz .. 200 MHz. One sampling period must be shorter than one
/// timer wrap (the task extends every timestamp from the previous one, at least once a period).
inline constexpr std::uint32_t kMinTimerHz = 1'000U;
inline constexpr std::uint32_t kMaxTimerHz = 200'000'000U;
/// Longest interval the estimators measure: 2^40 timer ticks (1.5 h at 200 MHz).
inline constexpr std::uint64_t kMaxIntervalTicks = std::uint64_t{1} << 40;

/// Learning: each learned pulse position is an exponential average with weight 2^-kLearnShift,
/// trusted once it has this many measurements within the pattern tolerance.
inline constexpr std::uint32_t kLearnShift = 3U;
inline constexpr std::uint8_t kConvergedUpdates = 4U;

/// Behind SpeedTask (capture_path.hpp): the learned-position tolerance the timer cannot see
/// (0.002 spacing), the pulse-health ratio margin before learning (0.25: timer tick and what the
/// acceleration leaves; the acceleration's own allowance is added per interval) and after (0.1).
inline constexpr std::uint64_t kPatternTolQ16 = 131U;
inline constexpr std::uint64_t kHealthMarginQ16 = 16'384U;
inline constexpr std::uint64_t kLearnedMarginQ16 = 6'554U;

}  // namespace rwtacho::core::calcfg
