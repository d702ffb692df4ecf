// Error-bound monitor (include/rwtacho/core/band_monitor.hpp).
#include "rwtacho/core/band_monitor.hpp"

namespace rwtacho::core {

namespace {
constexpr std::uint16_t saturatingIncrement(std::uint16_t v) { return v == UINT16_MAX ? v : static_cast<std::uint16_t>(v + 1U); }
constexpr std::uint32_t saturatingIncrement32(std::uint32_t v) { return v == UINT32_MAX ? v : v + 1U; }
// Keeps every product below 2^63 whatever a misconfigured reference holds (see static_assert).
constexpr std::uint64_t kRefLimitQ16 = std::uint64_t{1} << 40;
static_assert(kRefLimitQ16 * cfg::kMaxPeriodsPerSample * (std::uint64_t{cfg::kMaxWindow} * cfg::kMaxPeriodsPerSample +
                                                          cfg::kMaxPeriodsPerSample) < (std::uint64_t{1} << 63),
              "drift allowance product overflows");
constexpr std::uint64_t clampRef(std::uint64_t v) { return v > kRefLimitQ16 ? kRefLimitQ16 : v; }
}  // namespace

void BandMonitor::configure(const MonitorConfig& c) {
  cfg_ = c;
  if (cfg_.persistSamples < 1U) {
    cfg_.persistSamples = 1U;
  }
  if (cfg_.clearSamples < 1U) {
    cfg_.clearSamples = 1U;
  }
  reset();
}

void BandMonitor::reset() {
  latched_ = false;
  violationsLow_ = 0U;
  violationsHigh_ = 0U;
  consecutive_ = 0U;
  maxConsecutive_ = 0U;
  goodRun_ = 0U;
}

MonitorVerdict BandMonitor::check(std::uint32_t count, std::uint16_t periods, const Reference& ref) {
  if (!ref.valid || periods == 0U) {
    return MonitorVerdict{false, false, false, 0U, UINT32_MAX, 0U};
  }
  const std::uint64_t k = (periods > cfg::kMaxPeriodsPerSample) ? cfg::kMaxPeriodsPerSample : periods;
  const std::uint64_t lag = (ref.lagPeriods > std::uint32_t{cfg::kMaxWindow} * cfg::kMaxPeriodsPerSample)
                                ? std::uint64_t{cfg::kMaxWindow} * cfg::kMaxPeriodsPerSample
                                : ref.lagPeriods;
  // U = k u + k a (lag + k) / 2, rounded up (Reference, estimator.hpp).
  const std::uint64_t drift = (clampRef(ref.aQ16) * k * (lag + k) + 1U) / 2U;
  const std::uint64_t u = clampRef(ref.uQ16) * k + drift;
  const model::fixed::CountBandU32 band = model::fixed::countBandQ16(clampRef(ref.xQ16) * k, u, cfg_.eQ16);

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
    if (consecutive_ >= cfg_.persistSamples) {
      latched_ = true;
    }
  } else {
    consecutive_ = 0U;
    if (latched_) {
      goodRun_ = saturatingIncrement(goodRun_);
      if (goodRun_ >= cfg_.clearSamples) {
        latched_ = false;
        goodRun_ = 0U;
      }
    }
  }
  return MonitorVerdict{true, low, high, band.lo, band.hi, u};
}

}  // namespace rwtacho::core
