// The core's telemetry: one plain struct per sample, fixed-size integers only, so a frame
// encoder (CAN, ../shared/ROADMAP.md) can pack it field by field. Faults are data: every anomaly
// the core sees is a bit in `status` and a counter here, never an assert.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rwtacho::core {

/// Bits of TachoTelemetry::status.
namespace status {
inline constexpr std::uint32_t kCountValid = 1U << 0;     ///< `count` holds a new sample
inline constexpr std::uint32_t kRefValid = 1U << 1;       ///< the monitor had a reference
inline constexpr std::uint32_t kBandChecked = 1U << 2;    ///< the count was checked against the band
inline constexpr std::uint32_t kBandLow = 1U << 3;        ///< count below the band (missed pulses?)
inline constexpr std::uint32_t kBandHigh = 1U << 4;       ///< count above the band (spurious pulses?)
inline constexpr std::uint32_t kFaultLatched = 1U << 5;   ///< persistence filter: band fault declared
inline constexpr std::uint32_t kOverrun = 1U << 6;        ///< the task missed ticks; count spans > 1 period
inline constexpr std::uint32_t kDuplicateTick = 1U << 7;  ///< step() ran twice for one tick (no new data)
inline constexpr std::uint32_t kResync = 1U
                                         << 8;  ///< window restarted: first sample, gap too long, or implausible count
inline constexpr std::uint32_t kTornSnapshot = 1U << 9;  ///< ISR snapshot could not be read consistently
inline constexpr std::uint32_t kImplausibleCount =
    1U << 10;  ///< count above what maxRpm allows: not averaged, window restarted
inline constexpr std::uint32_t kSpeedSaturated = 1U << 11;  ///< speed beyond the RpmQ16 range
inline constexpr std::uint32_t kExternalRef = 1U << 12;     ///< reference is external (commanded speed)
inline constexpr std::uint32_t kNotConfigured = 1U << 13;   ///< configure() has not succeeded
inline constexpr std::uint32_t kWindowFull = 1U << 14;      ///< moving average holds its full length
/// avgSpeedRpmQ16 / avgCountQ16 are this step's average of a full window that holds no flagged
/// count and no resync gap. Without it they hold the last average computed (possibly partial).
inline constexpr std::uint32_t kAvgValid = 1U << 15;
/// Do not use speedRpmQ16 or avgSpeedRpmQ16 as the wheel speed: a fault is latched, or this
/// count was flagged (band or implausible).
inline constexpr std::uint32_t kNotTrustworthy = 1U << 16;
inline constexpr std::uint32_t kFaultClearedByCommand = 1U
                                                        << 17;  ///< last unlatch was clearFault(); until the next latch
inline constexpr std::uint32_t kFaultClearedBySamples =
    1U << 18;  ///< last unlatch was clearSamples good counts; until the next latch
/// The monitor checks against a held reference (the last window without a flagged count, aged
/// by the time since): counts since then were flagged, and the window is refilling.
inline constexpr std::uint32_t kHoldingReference = 1U << 19;
inline constexpr std::uint32_t kConfigRejected =
    1U << 20;  ///< the last configure() failed: lastConfigError; the previous configuration runs
inline constexpr std::uint32_t kNoTickYet = 1U << 21;  ///< the latch has not ticked since power-on: nothing to count
// ---- capture-timer estimators (TachoConfig::estimator; appended, issue 11) ----
/// estCountQ16 / estSpeedRpmQ16 / estUncertaintyQ16 are the capture estimator's (else the
/// moving average's, as avgCountQ16 with its claim)
inline constexpr std::uint32_t kCaptureEstimate = 1U << 22;
/// pulse health flagged a dead pulse in this sample (pulseFaultIndex: which; missingPulses)
inline constexpr std::uint32_t kPulseMissing = 1U << 23;
/// pulse health flagged a spurious edge in this sample: a doubled pulse, a chattering magnet
inline constexpr std::uint32_t kPulseSpurious = 1U << 24;
/// every pulse's position is learned (the calibrated estimator has converged)
inline constexpr std::uint32_t kPatternLearned = 1U << 25;
/// the edge ring dropped timestamps in this sample (ring full; the pulses are still numbered)
inline constexpr std::uint32_t kEdgesDropped = 1U << 26;
}  // namespace status

/// One sample's telemetry. No implicit padding (136 bytes on every target): a frame encoder may
/// copy fields one by one. The first 88 bytes are the layout before issue 11, unchanged; the
/// capture-estimator and pulse-health fields are appended. Which field a consumer may use under
/// which status bits: docs/flight-core.md section 4.6.
struct TachoTelemetry {
  std::uint64_t avgCountQ16;               ///< moving-average count per period, Q16 (64 bit: up to 419 418 counts)
  std::uint64_t refCountQ16;               ///< the monitor's expected count per period, Q16 (64 bit)
  std::uint64_t refUncertaintyQ16;         ///< the band's +- U for this sample, Q16 counts (64 bit)
  std::uint32_t sampleIndex;               ///< tick number of this sample; a jump > 1 means lost samples
  std::uint32_t count;                     ///< mcnt: pulses counted in this sample
  std::uint16_t periods;                   ///< sampling periods the count spans (1 unless overrun)
  std::uint16_t windowFill;                ///< entries in the moving average
  std::int32_t speedRpmQ16;                ///< w_M of this count (Table 1), RpmQ16
  std::int32_t avgSpeedRpmQ16;             ///< moving-average speed (resolution eq 16), RpmQ16
  std::uint32_t bandLo;                    ///< lowest healthy count for this sample
  std::uint32_t bandHi;                    ///< highest healthy count for this sample
  std::uint32_t status;                    ///< status:: bits
  std::uint32_t overrunTicks;              ///< total ticks missed by the task (F Prime slip counter)
  std::uint32_t violationsLow;             ///< total counts below the band
  std::uint32_t violationsHigh;            ///< total counts above the band
  std::uint32_t duplicateTicks;            ///< total step() calls without a new tick
  std::uint32_t tornSnapshots;             ///< total inconsistent snapshot reads
  std::uint32_t implausibleCounts;         ///< total counts above the physical maximum
  std::uint16_t consecutiveViolations;     ///< current run of out-of-band samples
  std::uint16_t maxConsecutiveViolations;  ///< high-water mark of that run
  std::uint16_t lastConfigError;           ///< ConfigError of the last configure() call (0 = ok)
  std::uint16_t heldGapPeriods;            ///< periods since the held reference's window ended (saturates)
  // ---- appended (issue 11): the configured estimator's output and pulse health ----
  std::uint64_t estCountQ16;               ///< the configured estimator's speed, Q16 counts per period
  std::uint64_t estUncertaintyQ16;         ///< the bound it claims: |true mean - estCountQ16| < this
  std::uint64_t remainingMisplacementQ16;  ///< misplacement the estimate still carries, Q16 spacings (e until learned)
  std::int32_t estSpeedRpmQ16;             ///< estCountQ16 as a speed, RpmQ16
  std::uint32_t missingPulses;             ///< total pulses pulse health flagged dead
  std::uint32_t spuriousEdges;             ///< total edges pulse health flagged spurious
  std::uint32_t droppedEdges;              ///< total edge timestamps the ring dropped
  std::uint32_t pulseFaultEdge;            ///< edge sequence number of the last pulse fault
  std::uint16_t pulseFaultIndex;           ///< pulse index (0..P-1) of the last pulse fault
  std::uint8_t pulseFaultKind;             ///< PulseFault of the last pulse fault (0 none, 1 missing, 2 spurious)
  std::uint8_t estimatorKind;              ///< EstimatorKind in force
};
static_assert(sizeof(TachoTelemetry) == 136U, "TachoTelemetry has implicit padding");
static_assert(offsetof(TachoTelemetry, heldGapPeriods) == 86U && offsetof(TachoTelemetry, estCountQ16) == 88U,
              "the pre-issue-11 layout (88 bytes) is kept; new fields only appended");

}  // namespace rwtacho::core
