// Error-bound monitor (include/rwtacho/core/band_monitor.hpp).
#include "rwtacho/core/band_monitor.hpp"

#include "rwtacho/model/narrow_div.hpp"

namespace rwtacho::core {

namespace {
constexpr std::uint16_t saturatingIncrement(std::uint16_t v) {
  return v == UINT16_MAX ? v : static_cast<std::uint16_t>(v + 1U);
}
constexpr std::uint32_t saturatingIncrement32(std::uint32_t v) { return v == UINT32_MAX ? v : v + 1U; }

// Clamps that keep every product below 2^63 whatever a misconfigured reference holds. None of them
// binds for a reference built from a validated configuration: x and u stay below 2^35 (419 420
// counts per period), a below 2^37 (1e5 rpm/s at P 256, Ts 2 s), the lag below
// 2 kMaxHoldPeriods + kMaxWindow kMaxPeriodsPerSample.
constexpr std::uint64_t kRefLimitQ16 = std::uint64_t{1} << 38;
constexpr std::uint64_t kAccelLimitQ16 = std::uint64_t{1} << 37;
constexpr std::uint64_t kMaxLag =
    2ULL * cfg::kMaxHoldPeriods + std::uint64_t{cfg::kMaxWindow} * cfg::kMaxPeriodsPerSample;
constexpr std::uint64_t kMaxK = cfg::kMaxPeriodsPerSample;
static_assert(kAccelLimitQ16 * kMaxK * (kMaxLag + kMaxK) < (std::uint64_t{1} << 63),
              "drift allowance product overflows");
static_assert(kAccelLimitQ16 * (kMaxLag + 2U * kMaxK) < (std::uint64_t{1} << 63), "rate bound overflows");
static_assert(kRefLimitQ16 * kMaxK < (std::uint64_t{1} << 62), "k x overflows");
// timing: the rate bound is at most the plausibility limit (< 2^35 Q16) times d <= 1/2 period
static_assert((std::uint64_t{cfg::kMaxCountsPerPeriod + 2U} << fx::kFracBits) * (fx::kOne / 2U + 1U) * kMaxK <
                  (std::uint64_t{1} << 63),
              "timing term overflows");
constexpr std::uint64_t clampTo(std::uint64_t v, std::uint64_t limit) { return v > limit ? limit : v; }
}  // namespace

void BandMonitor::configure(const MonitorConfig& c) {
  cfg_ = c;
  if (cfg_.persistSamples < 1U) {
    cfg_.persistSamples = 1U;
  }
  if (cfg_.clearSamples < 1U) {
    cfg_.clearSamples = 1U;
  }
  cfg_.timingQ16 = clampTo(cfg_.timingQ16, fx::kOne / 2U + 1U);
  cfg_.maxRateQ16 = clampTo(cfg_.maxRateQ16, std::uint64_t{cfg::kMaxCountsPerPeriod + 2U} << fx::kFracBits);
  // the current runs restart (the new band is another band); the latch and counters are history
  consecutive_ = 0U;
  goodRun_ = 0U;
}

void BandMonitor::reset() {
  latched_ = false;
  lastClear_ = FaultClear::None;
  violationsLow_ = 0U;
  violationsHigh_ = 0U;
  consecutive_ = 0U;
  maxConsecutive_ = 0U;
  goodRun_ = 0U;
}

void BandMonitor::clearFault() {
  if (latched_) {
    lastClear_ = FaultClear::ByCommand;
  }
  latched_ = false;
  consecutive_ = 0U;
  goodRun_ = 0U;
}

void BandMonitor::resetHistory() {
  violationsLow_ = 0U;
  violationsHigh_ = 0U;
  maxConsecutive_ = consecutive_;
}

MonitorVerdict BandMonitor::check(std::uint32_t count, std::uint16_t periods, const Reference& ref) {
  if (!ref.valid || periods == 0U) {
    return MonitorVerdict{false, false, false, 0U, UINT32_MAX, 0U};
  }
  const std::uint64_t k = clampTo(periods, kMaxK);
  const std::uint64_t lag = clampTo(ref.lagPeriods, kMaxLag);
  const std::uint64_t a = clampTo(ref.aQ16, kAccelLimitQ16);
  const std::uint64_t x = clampTo(ref.xQ16, kRefLimitQ16);
  const std::uint64_t ub = clampTo(ref.uQ16, kRefLimitQ16);
  // U = k u + k a (lag + k) / 2, rounded up (Reference, estimator.hpp).
  const std::uint64_t drift = (a * k * (lag + k) + 1U) / 2U;
  std::uint64_t u = ub * k + drift;
  if (cfg_.timingQ16 != 0U) {
    // J = r d (1 + k / span): r bounds the pulse rate at every boundary involved (the window's
    // mean rate, its drift to the end of this sample, the window's own timing error), capped at
    // the plausibility limit.
    const std::uint64_t rate =
        x + ub + (a * (lag + 2U * k) + 1U) / 2U + ((cfg_.maxRateQ16 * cfg_.timingQ16 + fx::kFracMask) >> fx::kFracBits);
    const std::uint64_t r = clampTo(rate, cfg_.maxRateQ16);
    const std::uint64_t rd = (r * cfg_.timingQ16 + fx::kFracMask) >> fx::kFracBits;
    const std::uint64_t span = ref.spanPeriods;
    u += rd + ((span == 0U) ? 0U : fx::divU64(rd * k + span - 1U, span));
  }
  const model::fixed::CountBandU32 band = model::fixed::countBandQ16(x * k, u, cfg_.eQ16);

  const bool low = count < band.lo;
  const bool high = count > band.hi;
  if (low) {
    violationsLow_ = saturatingIncrement32(violationsLow_);
  }
  if (high) {
    violationsHigh_ = saturatingIncrement32(violationsHigh_);
  }
  if (low || high) {
    consecutive_ = saturatingIncrement(consecutive_);
    maxConsecutive_ = consecutive_ > maxConsecutive_ ? consecutive_ : maxConsecutive_;
    goodRun_ = 0U;
    if (consecutive_ >= cfg_.persistSamples && !latched_) {
      latched_ = true;
      lastClear_ = FaultClear::None;
    }
  } else {
    consecutive_ = 0U;
    if (latched_) {
      goodRun_ = saturatingIncrement(goodRun_);
      if (goodRun_ >= cfg_.clearSamples) {
        latched_ = false;
        lastClear_ = FaultClear::BySamples;
        goodRun_ = 0U;
      }
    }
  }
  return MonitorVerdict{true, low, high, band.lo, band.hi, u};
}

}  // namespace rwtacho::core
