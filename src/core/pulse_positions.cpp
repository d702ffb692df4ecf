// Learned pulse pattern (include/rwtacho/core/pulse_positions.hpp).
#include "rwtacho/core/pulse_positions.hpp"

namespace rwtacho::core {

namespace {
// Offsets beyond two spacings are not misplacement (validate keeps theta_e below 360/P): clamp so
// every sum below stays far inside int32.
constexpr std::int64_t kMaxOffsetQ16 = 131'072;  // 2 spacings, Q16
constexpr std::int64_t kLearnDiv = static_cast<std::int64_t>(1U << calcfg::kLearnShift);
constexpr std::uint64_t kMaxErrQ16 = std::uint64_t{1} << 17;
constexpr std::int64_t clampOffset(std::int64_t v) {
  return v > kMaxOffsetQ16 ? kMaxOffsetQ16 : (v < -kMaxOffsetQ16 ? -kMaxOffsetQ16 : v);
}
constexpr std::uint64_t absDiff(std::int64_t a, std::int64_t b) {
  return a > b ? static_cast<std::uint64_t>(a - b) : static_cast<std::uint64_t>(b - a);
}
}  // namespace

void PulsePositions::configure(std::uint32_t pulsesPerRev, std::uint64_t tolQ16) {
  pulses_ = pulsesPerRev > calcfg::kMaxPulses ? calcfg::kMaxPulses : pulsesPerRev;
  tolQ16_ = tolQ16 > kMaxErrQ16 ? kMaxErrQ16 : tolQ16;
  reset();
}

void PulsePositions::reset() {
  offset_.fill(0);
  errQ16_.fill(0U);
  updates_.fill(0U);
  verified_.fill(0U);
  epoch_ = 0U;
  convergedPulses_ = 0U;
  restarts_ = 0U;
}

void PulsePositions::suspectAll() {
  if (epoch_ == UINT16_MAX) {
    verified_.fill(0U);  // after 65 535 suspicions: no stale epoch may match again
    epoch_ = 1U;
  } else {
    ++epoch_;
  }
}

void PulsePositions::forget(std::uint32_t pulse) {
  if (pulse >= pulses_ || updates_[pulse] == 0U) {
    return;
  }
  if (updates_[pulse] >= calcfg::kConvergedUpdates) {
    --convergedPulses_;
    ++restarts_;
  }
  updates_[pulse] = 0U;
  errQ16_[pulse] = 0U;
}

void PulsePositions::learn(const PositionSample& s) {
  if (s.pulse >= pulses_) {
    return;
  }
  const std::uint32_t k = s.pulse;
  const std::int64_t meas = clampOffset(s.offsetQ16);
  const std::uint64_t err = s.errQ16 > kMaxErrQ16 ? kMaxErrQ16 : s.errQ16;
  verified_[k] = epoch_;  // a measurement since the last suspicion: agreeing or relearning
  if (updates_[k] == 0U) {
    offset_[k] = static_cast<std::int32_t>(meas);
    errQ16_[k] = static_cast<std::uint32_t>(err);
    updates_[k] = 1U;
    return;
  }
  const bool wasConverged = updates_[k] >= calcfg::kConvergedUpdates;
  // Both the learned value and this measurement are within tol + their bounds of the truth.
  if (absDiff(meas, offset_[k]) > 2U * tolQ16_ + err + errQ16_[k]) {
    offset_[k] = static_cast<std::int32_t>(meas);
    errQ16_[k] = static_cast<std::uint32_t>(err);
    updates_[k] = 1U;
    if (wasConverged) {
      --convergedPulses_;
      ++restarts_;
    }
    return;
  }
  // Exponential average (the division truncates toward zero; the bound below covers the LSB).
  const std::int64_t diff = meas - offset_[k];
  const std::int64_t step = diff / kLearnDiv;
  offset_[k] = static_cast<std::int32_t>(clampOffset(offset_[k] + step));
  const std::uint64_t bound = err + 1U;
  errQ16_[k] = bound > errQ16_[k] ? static_cast<std::uint32_t>(bound) : errQ16_[k];
  if (updates_[k] < UINT8_MAX) {
    ++updates_[k];
  }
  if (!wasConverged && updates_[k] >= calcfg::kConvergedUpdates) {
    ++convergedPulses_;
  }
}

}  // namespace rwtacho::core
