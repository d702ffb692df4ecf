// Compile-time capacities of the flight core and the embedded default configuration.
//
// Every capacity is a constant here, with the static_asserts that keep the integer arithmetic of
// the core inside its types (F Prime config/*Cfg.hpp, OSAL OSAL_CONFIG_MAX_*). Runtime values
// (TachoConfig) are checked against these by validate().
#pragma once

#include <cstdint>

#include "rwtacho/model/equations.hpp"

namespace rwtacho::core::cfg {

/// Largest moving-average window (entries). The window's runtime length is 1..kMaxWindow.
inline constexpr std::uint16_t kMaxWindow = 128U;
static_assert(kMaxWindow >= 1U && kMaxWindow <= 4096U, "window capacity out of range");

/// Pulses per revolution and sampling period accepted by the core (the model's proven range).
inline constexpr std::uint32_t kMinPulsesPerRev = 1U;
inline constexpr std::uint32_t kMaxPulsesPerRev = model::fixed::kMaxPulsesPerRev;
inline constexpr std::uint32_t kMinSamplePeriodUs = model::fixed::kMinSamplePeriodUs;
inline constexpr std::uint32_t kMaxSamplePeriodUs = model::fixed::kMaxSamplePeriodUs;

/// Fastest wheel the Q16 speed format represents (RpmQ16 saturates above).
inline constexpr std::uint32_t kMaxRpm = 32767U;
/// Most pulses one sampling period can hold at kMaxRpm, P = 256, Ts = 2 s, with a tick up to
/// Ts/2 late (TachoConfig::tickTimingUs): 419'418.
inline constexpr std::uint32_t kMaxCountsPerPeriod = static_cast<std::uint32_t>(
    (std::uint64_t{kMaxRpm} * kMaxPulsesPerRev * (kMaxSamplePeriodUs + kMaxSamplePeriodUs / 2U) + 59'999'999ULL) /
    model::fixed::kMicrosPerMinute);

/// A sample may span at most this many sampling periods (the task ran late); beyond it the
/// window restarts (the speed is too stale to average with).
inline constexpr std::uint16_t kMaxPeriodsPerSample = 16U;

/// The window's running sum stays below the bound speedFromCountsQ16 accepts.
static_assert(std::uint64_t{kMaxWindow} * kMaxPeriodsPerSample * kMaxCountsPerPeriod <= model::fixed::kMaxSumCounts,
              "moving-average sum can exceed the eq 16 bound");
static_assert(std::uint32_t{kMaxWindow} * kMaxPeriodsPerSample <= model::fixed::kMaxPeriodsInSum,
              "window periods exceed the eq 16 bound");

/// Bounded retries of a torn ISR snapshot read before the sample is flagged.
inline constexpr std::uint32_t kMaxSnapshotRetries = 4U;

// ---- the embedded default configuration (the paper's Table 1 wheel) ----
inline constexpr std::uint32_t kDefaultPulsesPerRev = 18U;
inline constexpr std::uint32_t kDefaultSamplePeriodUs = 100'000U;  // 0.1 s
/// 18 samples: eq 32 at 33.33 rpm, a full revolution at the slowest speed the wheel is expected
/// to hold for long.
inline constexpr std::uint16_t kDefaultWindow = 18U;
inline constexpr std::uint32_t kDefaultThetaEMilliDeg = 1'000U;  // 1 deg, the paper's example
inline constexpr std::uint16_t kDefaultPersistSamples = 3U;
inline constexpr std::uint16_t kDefaultClearSamples = 18U;
inline constexpr std::uint32_t kDefaultMaxAccelRpmPerSec = 100U;
/// 50 us: a hardware timer whose interrupt latches the counter. Cortex-M interrupt entry is
/// 12-16 cycles (< 1 us at 48 MHz); the rest is headroom for higher-priority interrupts and
/// masked sections ahead of the tick ISR. A tick from an OS timer thread needs its own measured
/// bound (the Linux CAN node sets it from its timerfd tick).
inline constexpr std::uint32_t kDefaultTickTimingUs = 50U;

/// Longest a held reference ages (periods since its window ended) before its drift allowance
/// stops growing; with 2^20 periods every product of the band stays below 2^63 (band_monitor.cpp).
inline constexpr std::uint32_t kMaxHoldPeriods = 1U << 20;
static_assert(kDefaultWindow <= kMaxWindow, "default window exceeds capacity");

}  // namespace rwtacho::core::cfg
