// An exact captured-edge stream for the capture-timer estimators' tests: a wheel with P pulses
// at k*360/P + d_k (integer nanodegrees), turning at a constant rate within each sampling
// period (the rate may change from one period to the next: steps, staircase ramps, reversal),
// sampled by a tick every Ts exactly, with a free-running capture timer of a given width.
// Edge times are exact rationals floored to the timer tick (what capture hardware latches).
// Faults: a dead pulse emits no edge; a doubled pulse emits a second edge `extraTicks` later;
// a chattering magnet emits `chatter` extra edges. Counting convention: a pulse at p is crossed
// in the period (t_(n-1), t_n] when phi(n-1) < p <= phi(n) (forward) or phi(n) <= p < phi(n-1)
// (reverse). Independent of the project's simulator and forward model.
#pragma once

#include <cmath>
#include <cstdint>

#include "rwtacho/core/edge_ring.hpp"
#include "rwtacho/core/speed_estimate.hpp"

namespace rwtacho::testing {

struct EdgeSample {
  std::uint32_t count;    ///< edges the counter saw in this period (spurious ones included)
  std::uint32_t tickRaw;  ///< timer value at the tick ending the period
  std::uint32_t edges;    ///< entries in `edge`
  core::CapturedEdge edge[1024];
};

/// `Recent`: edges remembered for edgeAt, 16 B each (a power of two; 4096: 64 KiB). The rigs
/// live in static storage (static_rig.hpp).
template <std::uint32_t Recent = 4096U>
class BasicCaptureWheel {
  static_assert((Recent & (Recent - 1U)) == 0U, "Recent must be a power of two");

 public:
  static constexpr std::int64_t kRev = 360'000'000'000LL;
  static constexpr std::uint32_t kRecent = Recent;

  BasicCaptureWheel(std::uint32_t pulses, const std::int64_t* offsetsNdeg, std::int64_t periodTicks,
                    std::uint8_t timerBits, std::int64_t startNdeg)
      : p_(pulses), periodTicks_(periodTicks), bits_(timerBits), phi_(startNdeg) {
    for (std::uint32_t k = 0U; k < pulses; ++k) {
      pos_[k] = static_cast<std::int64_t>(k) * kRev / static_cast<std::int64_t>(pulses) + offsetsNdeg[k];
    }
  }
  void setRate(std::int64_t ndegPerPeriod) { rate_ = ndegPerPeriod; }
  /// Constant acceleration within each period (ndeg per period^2, even, forward rotation only):
  /// the angle is quadratic in time, the rate continuous.
  void setAccel(std::int64_t ndegPerPeriodSq) { accel_ = ndegPerPeriodSq; }
  std::int64_t rate() const { return rate_; }
  void setDeadPulse(std::int32_t k) { dead_ = k; }
  void setDoubledPulse(std::int32_t k, std::int64_t extraTicks) {
    doubled_ = k;
    extraTicks_ = extraTicks;
  }
  void setChatter(std::int32_t k, std::uint32_t extraEdges, std::int64_t spacingTicks) {
    chatter_ = k;
    chatterEdges_ = extraEdges;
    extraTicks_ = spacingTicks;
  }
  void setOffsets(const std::int64_t* offsetsNdeg) {
    for (std::uint32_t k = 0U; k < p_; ++k) {
      pos_[k] = static_cast<std::int64_t>(k) * kRev / static_cast<std::int64_t>(p_) + offsetsNdeg[k];
    }
  }

  /// The timer value at t ticks.
  std::uint32_t raw(std::int64_t t) const {
    const std::uint64_t mask = bits_ >= 32U ? 0xFFFFFFFFULL : ((1ULL << bits_) - 1U);
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t) & mask);
  }
  std::uint32_t tickRaw() const { return raw(t_); }

  /// Turns one period at the current rate; fills `s` with its edges and the tick.
  void turn(EdgeSample& s) {
    const std::int64_t phi0 = phi_;
    const std::int64_t phi1 = phi_ + rate_ + accel_ / 2;
    s.edges = 0U;
    s.count = 0U;
    const bool fwd = rate_ >= 0;
    const std::int64_t lo = fwd ? phi0 : phi1;
    const std::int64_t hi = fwd ? phi1 : phi0;
    const std::int64_t spacing = kRev / static_cast<std::int64_t>(p_);
    // pulse slots j (global index, k = j mod P) whose angle can lie in [lo - s, hi + s]
    const std::int64_t jLo = floorDiv(lo, spacing) - 2;
    const std::int64_t jHi = floorDiv(hi, spacing) + 2;
    const std::int64_t n = jHi - jLo + 1;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t j = fwd ? jLo + i : jHi - i;
      const std::int64_t rev = floorDiv(j, static_cast<std::int64_t>(p_));
      const auto k = static_cast<std::int32_t>(j - rev * static_cast<std::int64_t>(p_));
      const std::int64_t pAngle = rev * kRev + pos_[k];
      const bool crossed = fwd ? (phi0 < pAngle && pAngle <= phi1) : (phi1 <= pAngle && pAngle < phi0);
      if (!crossed || k == dead_) {
        continue;
      }
      const std::int64_t dist = fwd ? pAngle - phi0 : phi0 - pAngle;
      const std::int64_t mag = fwd ? rate_ : -rate_;
      const double exact = accel_ == 0 ? static_cast<double>(t_) + static_cast<double>(dist) *
                                                                       static_cast<double>(periodTicks_) /
                                                                       static_cast<double>(mag)
                                       : quadExact(dist);
      const std::int64_t te = t_ + (accel_ == 0 ? mulDiv(dist, periodTicks_, mag) : quadTime(dist));
      emit(s, te, pAngle, exact);
      if (k == doubled_) {
        emit(s, te + extraTicks_, pAngle, exact);
      }
      if (k == chatter_) {
        for (std::uint32_t c = 1U; c <= chatterEdges_; ++c) {
          emit(s, te + extraTicks_ * static_cast<std::int64_t>(c), pAngle, exact);
        }
      }
    }
    phi_ = phi1;
    rate_ += accel_;
    t_ += periodTicks_;
    s.tickRaw = raw(t_);
  }

  /// The true angle and exact time of a recent edge captured at `floorTicks` (the newest such
  /// edge); false when it is older than the last kRecent edges.
  bool edgeAt(std::int64_t floorTicks, std::int64_t& angleNdeg, double& exactTicks) const {
    for (std::uint32_t i = 0U; i < kRecent && i < seq_; ++i) {
      const RecentEdge& r = recent_[(seq_ - 1U - i) & (kRecent - 1U)];
      if (r.floorLow == static_cast<std::uint32_t>(floorTicks)) {
        angleNdeg = r.angle;
        exactTicks = static_cast<double>(floorTicks) + static_cast<double>(r.frac);
        return true;
      }
    }
    return false;
  }
  std::int64_t phi() const { return phi_; }
  std::int64_t timeTicks() const { return t_; }
  std::uint32_t edgeTotal() const { return seq_; }

  static std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
  }

 private:
  // floor(a * b / c) for a, b, c > 0 with a * b < 2^63 (checked by the ranges the tests use)
  static std::int64_t mulDiv(std::int64_t a, std::int64_t b, std::int64_t c) { return (a * b) / c; }
  // time (ticks into the period) at which the angle has grown by d: (a/2) u^2 + r u = d,
  // u = 2 d / (r + sqrt(r^2 + 2 a d)) (the cancellation-free root), floored to the tick
  double quadExact(std::int64_t d) const {
    const double r = static_cast<double>(rate_);
    const double a = static_cast<double>(accel_);
    const double dd = static_cast<double>(d);
    const double u = 2.0 * dd / (r + std::sqrt(r * r + 2.0 * a * dd));
    return static_cast<double>(t_) + u * static_cast<double>(periodTicks_);
  }
  std::int64_t quadTime(std::int64_t d) const {
    const auto te = static_cast<std::int64_t>(std::floor(quadExact(d))) - t_;
    return te > periodTicks_ ? periodTicks_ : te;
  }
  void emit(EdgeSample& s, std::int64_t te, std::int64_t angle, double exact) {
    recent_[seq_ & (kRecent - 1U)] =
        RecentEdge{angle, static_cast<std::uint32_t>(te), static_cast<float>(exact - static_cast<double>(te))};
    ++seq_;
    ++s.count;
    if (s.edges < 1024U) {
      s.edge[s.edges] = core::CapturedEdge{seq_, raw(te)};
      ++s.edges;
    }
  }

  // 16 bytes: the low 32 bits of the captured time (unique within kRecent edges) and the exact
  // time's fraction above it
  struct RecentEdge {
    std::int64_t angle;
    std::uint32_t floorLow;
    float frac;
  };
  RecentEdge recent_[kRecent] = {};
  std::uint32_t p_;
  std::int64_t pos_[256] = {};
  std::int64_t periodTicks_;
  std::uint8_t bits_;
  std::int64_t phi_;
  std::int64_t rate_ = 0;
  std::int64_t accel_ = 0;
  std::int64_t t_ = 0;
  std::uint32_t seq_ = 0U;
  std::int32_t dead_ = -1;
  std::int32_t doubled_ = -1;
  std::int32_t chatter_ = -1;
  std::uint32_t chatterEdges_ = 0U;
  std::int64_t extraTicks_ = 0;
};

using CaptureWheel = BasicCaptureWheel<>;

/// The true mean speed over the last `periods` periods, Q16 counts per period, rounded down
/// (exact to < 1 LSB): dPhi * P / (360e9 * periods).
inline std::uint64_t trueMeanQ16(std::int64_t dPhiNdeg, std::uint32_t pulses, std::uint32_t periods) {
  const std::int64_t mag = dPhiNdeg < 0 ? -dPhiNdeg : dPhiNdeg;
  const auto num = static_cast<std::uint64_t>(mag) * pulses;  // < 2^63 for the ranges used
  const std::uint64_t rev = 360'000'000'000ULL;
  const std::uint64_t whole = num / rev;
  const std::uint64_t frac = ((num % rev) << 16U) / rev;
  return ((whole << 16U) + frac) / periods;
}

/// A claim about the span between two captured edges: the true mean over the exact span,
/// (angle_b - angle_a) P / 360e9 spacings over (t_b - t_a) exact ticks, times Ts in ticks, is
/// within x +- u (+1 LSB for double rounding). False when the edges are no longer known.
template <typename Wheel>
bool holdsOverEdges(const Wheel& w, const core::SpeedEstimate& e, std::uint32_t pulses, double periodTicks) {
  std::int64_t a0 = 0;
  std::int64_t a1 = 0;
  double t0 = 0.0;
  double t1 = 0.0;
  if (!w.edgeAt(static_cast<std::int64_t>(e.fromTicks), a0, t0) ||
      !w.edgeAt(static_cast<std::int64_t>(e.toTicks), a1, t1)) {
    return false;
  }
  const double da = static_cast<double>(a1 > a0 ? a1 - a0 : a0 - a1) * static_cast<double>(pulses) / 360e9;
  const double truth = da * periodTicks / (t1 - t0) * 65536.0;
  const double x = static_cast<double>(e.xQ16);
  const double err = x > truth ? x - truth : truth - x;
  return err < static_cast<double>(e.uQ16) + 1.0;
}

}  // namespace rwtacho::testing
