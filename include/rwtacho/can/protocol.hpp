// The rwtacho CAN protocol (version kProtocolVersion): the one source table of every message and signal.
// docs/can-protocol.md explains it; the DBC (docs/rwtacho.dbc) and the encoders/decoders
// (can/signal_codec.hpp) are both generated from this table, and a test checks that the
// committed DBC equals the generated one, so they cannot drift apart.
//
// Classic CAN, 11-bit identifiers: id = (message code << 4) | node id. The message code comes
// first so that arbitration orders by function (CANopen's function-code layout): events win
// over counters, counters over telemetry, telemetry over commands. Node ids: the wheel 1, the
// flight node 2 (kWheelNode, kFswNode); commands carry the addressee's node id, replies and
// periodic frames the sender's. Every signal is little-endian (Intel, DBC @1), unsigned unless
// it says signed, raw value times `factor` is the physical value. Byte 0 of every frame is a
// rolling 8-bit sequence number (per message id, +1 per frame), so loss, duplicates and
// reordering are visible on the bus and counted apart from the socket's own drop counter.
//
// No heap, no exceptions, no floating point: the tables are constexpr data usable on an MCU.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rwtacho::can {

/// 2: the telemetry set grew from six frames to eight (TEL_ESTIMATE, TEL_PULSE appended; the
/// first six unchanged but for TEL_SPEED.version). 3: a ninth, TEL_TIMING (the instant the
/// latched total refers to). 4: a tenth, TEL_EDGES (an earlier tick on the wheel's clock and the
/// count there). A receiver decodes version-1 to version-3 sets too.
inline constexpr std::uint8_t kProtocolVersion = 4U;
inline constexpr std::uint8_t kWheelNode = 1U;
inline constexpr std::uint8_t kFswNode = 2U;

/// Message codes (the high 7 bits of the 11-bit id).
enum class Msg : std::uint8_t {
  FswEvent = 0x08,
  WheelCounter = 0x10,
  WheelHeartbeat = 0x11,
  WheelEdges = 0x12,
  TelSample = 0x20,
  TelSpeed = 0x21,
  TelBand = 0x22,
  TelStatus = 0x23,
  TelCounters = 0x24,
  TelFaults = 0x25,
  TelEstimate = 0x26,
  TelPulse = 0x27,
  TelTiming = 0x2A,
  TelEdges = 0x2B,
  FswHeartbeat = 0x28,
  FswConfig = 0x29,
  CmdWheelSpeed = 0x18,
  CmdWheelEffect = 0x19,
  CmdFswClearFault = 0x30,
  CmdFswConfigure = 0x31,
  CmdAck = 0x38,
};

inline constexpr std::uint32_t frameId(Msg m, std::uint8_t node) {
  return (static_cast<std::uint32_t>(m) << 4U) | (node & 0x0FU);
}

/// What an encoder does with a value beyond the signal's range.
enum class Overflow : std::uint8_t {
  Wrap,      ///< keeps the low bits (rolling counters: the receiver takes wrapping differences)
  Saturate,  ///< clamps to the range (totals and magnitudes: a stuck maximum says "at least")
};

struct SignalDef {
  const char* name;
  std::uint8_t startBit;  ///< LSB position, Intel order (bit i of byte b is 8*b + i)
  std::uint8_t bits;      ///< 1..32
  bool isSigned;          ///< two's complement
  Overflow overflow;
  const char* factor;  ///< physical = raw * factor (decimal text, exact in the DBC)
  const char* unit;
  const char* comment;
  const char* values;  ///< DBC value table "1 \"name\" 2 \"name\"", or nullptr
};

/// The three kinds of signal the protocol has, so each table row names only what varies.
/// An unsigned field, factor 1, saturating (totals, magnitudes, enumerations with `values`).
constexpr SignalDef field(const char* name, std::uint8_t startBit, std::uint8_t bits, const char* unit,
                          const char* comment, const char* values = nullptr) {
  return {name, startBit, bits, false, Overflow::Saturate, "1", unit, comment, values};
}
/// An unsigned field, factor 1, wrapping (rolling counters, clocks, bit words).
constexpr SignalDef rolling(const char* name, std::uint8_t startBit, std::uint8_t bits, const char* unit,
                            const char* comment) {
  return {name, startBit, bits, false, Overflow::Wrap, "1", unit, comment, nullptr};
}
/// A scaled (and possibly signed) saturating field: physical = raw * factor.
constexpr SignalDef scaled(const char* name, std::uint8_t startBit, std::uint8_t bits, bool isSigned,
                           const char* factor, const char* unit, const char* comment) {
  return {name, startBit, bits, isSigned, Overflow::Saturate, factor, unit, comment, nullptr};
}

/// A message's signals, in frame order (byte 0, the sequence number, first).
struct SignalList {
  const SignalDef* const* items;
  std::uint8_t count;
  constexpr const SignalDef* const* begin() const { return items; }
  constexpr const SignalDef* const* end() const { return items + count; }
};
template <std::size_t N>
constexpr SignalList signalsOf(const SignalDef* const (&list)[N]) {
  static_assert(N >= 1U && N <= 64U, "a classic frame holds 1..64 signals");
  return {list, static_cast<std::uint8_t>(N)};
}

enum class Sender : std::uint8_t { Wheel, Fsw, Ground };

struct MessageDef {
  Msg msg;
  std::uint8_t node;  ///< node id in the DBC's frame id (sender, or addressee of a command)
  const char* name;
  std::uint8_t dlc;       ///< exact length; any other DLC is a bad frame
  std::uint16_t cycleMs;  ///< nominal period; 0: sent on event
  Sender sender;
  SignalList signals;
  const char* comment;
};

inline constexpr SignalDef kSeq = rolling("seq", 0, 8, "", "rolling sequence number of this message id, +1 per frame");
inline constexpr const char* kRpmQ16 = "0.0000152587890625";  // 2^-16: RpmQ16 raw -> rpm

// ---- wheel -> bus ----
namespace wheel_counter {
inline constexpr SignalDef kEdgeCount =
    rolling("edge_count", 8, 32, "edges", "cumulative tacho edges since the wheel electronics started (wraps at 2^32)");
inline constexpr SignalDef kLastEdgeUs =
    rolling("last_edge_time", 40, 24, "us", "wheel clock at the last counted edge, modulo 2^24 us (16.78 s)");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kEdgeCount, &kLastEdgeUs};
}  // namespace wheel_counter

/// Edge events (optional, rwtacho wheel --edge-events): every counted edge's time in the wheel's
/// clock, one or two edges a frame. Late frames lose nothing: each edge carries its own time.
namespace wheel_edges {
inline constexpr SignalDef kFirstEdge =
    rolling("first_edge", 8, 16, "edges", "number of the frame's first edge: the low 16 bits of its cumulative count");
inline constexpr SignalDef kEdgeTime =
    rolling("edge_time", 24, 24, "us", "wheel clock at that edge, modulo 2^24 us (16.78 s)");
inline constexpr SignalDef kNextDelta = field("next_delta", 48, 16, "us",
                                              "1 + the time from that edge to the next one (edge first_edge + 1, in "
                                              "this frame); 0: the frame holds one edge");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kFirstEdge, &kEdgeTime, &kNextDelta};
}  // namespace wheel_edges

namespace wheel_heartbeat {
inline constexpr SignalDef kState =
    field("state", 8, 8, "", "wheel electronics state", "0 \"booting\" 1 \"running\" 2 \"stopped\"");
inline constexpr SignalDef kSpeedCmd =
    scaled("speed_cmd", 16, 16, true, "1", "rpm", "commanded wheel speed, whole rpm");
inline constexpr SignalDef kUptimeMs =
    rolling("uptime", 32, 32, "ms", "time since the wheel electronics started; a decrease is a restart");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kState, &kSpeedCmd, &kUptimeMs};
}  // namespace wheel_heartbeat

// ---- flight node -> bus: per-sample telemetry, ten frames sharing one seq per sample ----
namespace tel_sample {
inline constexpr SignalDef kSampleIndex =
    rolling("sample_index", 8, 32, "", "tick number of this sample; a jump > 1 means samples lost in the node");
inline constexpr SignalDef kCount = field("count", 40, 24, "pulses", "mcnt: pulses counted in this sample");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kSampleIndex, &kCount};
}  // namespace tel_sample

namespace tel_speed {
inline constexpr SignalDef kAvgSpeed =
    scaled("avg_speed", 8, 32, true, kRpmQ16, "rpm", "moving-average speed, RpmQ16 (raw / 65536 rpm)");
inline constexpr SignalDef kPeriods =
    field("periods", 40, 8, "", "sampling periods the count spans (1 unless the task overran)");
inline constexpr SignalDef kWindowFill = field("window_fill", 48, 8, "", "entries in the moving average");
inline constexpr SignalDef kVersion =
    field("version", 56, 8, "",
          "telemetry layout version (4: ten parts; 3: the first nine; 2: the first eight; 1: the first six)");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kAvgSpeed, &kPeriods, &kWindowFill, &kVersion};
}  // namespace tel_speed

namespace tel_band {
inline constexpr SignalDef kBandLo = field("band_lo", 8, 24, "pulses", "lowest healthy count for this sample");
inline constexpr SignalDef kBandHi = field("band_hi", 32, 24, "pulses", "highest healthy count for this sample");
inline constexpr SignalDef kConsecutive =
    field("consecutive_violations", 56, 8, "", "current run of out-of-band samples");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kBandLo, &kBandHi, &kConsecutive};
}  // namespace tel_band

namespace tel_status {
inline constexpr SignalDef kStatus =
    rolling("status", 8, 32, "", "flight core status bits (core/telemetry.hpp status::)");
inline constexpr SignalDef kNodeFlags =
    rolling("node_flags", 40, 16, "", "flight node bits (NodeFlag below, docs/can-protocol.md)");
inline constexpr SignalDef kMaxConsecutive =
    field("max_consecutive_violations", 56, 8, "", "high-water mark of consecutive out-of-band samples");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kStatus, &kNodeFlags, &kMaxConsecutive};
}  // namespace tel_status

namespace tel_counters {
inline constexpr SignalDef kOverrunTicks = field("overrun_ticks", 8, 16, "", "total sampling ticks the task missed");
inline constexpr SignalDef kRxDropped =
    field("rx_dropped", 24, 16, "frames", "frames the kernel dropped at the node's socket (SO_RXQ_OVFL)");
inline constexpr SignalDef kBadFrames =
    field("bad_frames", 40, 16, "frames", "received frames rejected: unknown id, wrong DLC, RTR, extended id");
inline constexpr SignalDef kWheelLost =
    field("wheel_frames_lost", 56, 8, "frames", "wheel counter frames missing by their sequence numbers");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kOverrunTicks, &kRxDropped, &kBadFrames, &kWheelLost};
}  // namespace tel_counters

namespace tel_faults {
inline constexpr SignalDef kViolationsLow = field("violations_low", 8, 16, "", "total counts below the band");
inline constexpr SignalDef kViolationsHigh = field("violations_high", 24, 16, "", "total counts above the band");
inline constexpr SignalDef kTxDropped =
    field("tx_dropped", 40, 16, "frames", "frames the node could not send (full transmit queue: ENOBUFS/EAGAIN)");
inline constexpr SignalDef kWheelDisorder =
    field("wheel_frames_disordered", 56, 8, "frames", "wheel counter frames duplicated or out of order");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kViolationsLow, &kViolationsHigh, &kTxDropped, &kWheelDisorder};
}  // namespace tel_faults

namespace tel_estimate {
inline constexpr SignalDef kEstSpeed = scaled("est_speed", 8, 32, true, kRpmQ16, "rpm",
                                              "the configured estimator's speed, RpmQ16 (status bit 22: a capture "
                                              "estimator's, else the moving average's)");
inline constexpr SignalDef kEstUncertainty = scaled("est_uncertainty", 40, 24, false, "0.0000152587890625", "pulses",
                                                    "the bound the estimator claims on its count per period, Q16");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kEstSpeed, &kEstUncertainty};
}  // namespace tel_estimate

namespace tel_pulse {
inline constexpr SignalDef kMissingPulses =
    field("missing_pulses", 8, 16, "pulses", "total pulses pulse health flagged dead (status bit 23 this sample)");
inline constexpr SignalDef kSpuriousEdges =
    field("spurious_edges", 24, 16, "edges", "total edges pulse health flagged spurious (status bit 24)");
inline constexpr SignalDef kDroppedEdges =
    field("dropped_edges", 40, 8, "edges", "total edge timestamps the capture ring dropped (status bit 26)");
inline constexpr SignalDef kFaultIndex =
    field("pulse_fault_index", 48, 10, "", "pulse index 0..P-1 of the last pulse fault");
inline constexpr SignalDef kFaultKind = field("pulse_fault_kind", 58, 2, "", "kind of the last pulse fault",
                                              "0 \"none\" 1 \"missing\" 2 \"spurious\" 3 \"moved\"");
inline constexpr SignalDef kEstimator = field("estimator", 60, 4, "", "the estimator in force",
                                              "0 \"moving_average\" 1 \"calibrated\" 2 \"t_method\" 3 \"mt_method\"");
inline constexpr const SignalDef* kSignals[] = {&kSeq,        &kMissingPulses, &kSpuriousEdges, &kDroppedEdges,
                                                &kFaultIndex, &kFaultKind,     &kEstimator};
}  // namespace tel_pulse

/// The sample boundary as it happened: the latched total is the one a wheel counter frame carried,
/// read by the wheel at (about) that frame's kernel receive time, not at the tick's nominal instant.
namespace tel_timing {
inline constexpr SignalDef kBoundaryOffset =
    scaled("boundary_offset", 8, 24, true, "1", "us",
           "kernel receive time of the wheel frame whose total this sample latched, minus the tick's nominal "
           "instant (node clock; node_flags bit 11 says it is known)");
inline constexpr SignalDef kBoundaryEdgeTime =
    rolling("boundary_edge_time", 32, 24, "us", "that frame's last_edge_time: wheel clock at the last edge counted");
inline constexpr SignalDef kWheelFrames =
    field("wheel_frames", 56, 8, "frames", "wheel counter frames received during this sample");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kBoundaryOffset, &kBoundaryEdgeTime, &kWheelFrames};
}  // namespace tel_timing

/// An earlier sample's boundary on the wheel's clock: the instant the node took for that set's
/// tick (its estimate of the tick on the wheel's clock), how many edges the count there differs
/// from the total the tick latched, and how far the nearest edges were on either side, from the
/// edge times the node knows by this tick (WHEEL_COUNTER totals, WHEEL_EDGES). `age` sets back
/// (the node waits about 80 ms, so a wheel frame late by that much still counts). A receiver then
/// knows the count exactly at any instant strictly between those two edges
/// (can/sample_boundaries.hpp).
namespace tel_edges {
inline constexpr SignalDef kTickInstant =
    rolling("tick_instant", 8, 24, "us", "that set's tick on the wheel's clock, as the node took it, modulo 2^24 us");
inline constexpr SignalDef kTickStep =
    scaled("tick_step", 32, 8, true, "1", "edges",
           "edges counted by that instant minus the total that tick latched (-128: not known)");
inline constexpr SignalDef kAge =
    field("age", 40, 4, "sets", "the set described: this many sets earlier (its sequence number minus this)");
inline constexpr SignalDef kEdgeBefore =
    field("edge_before", 44, 10, "us", "1 + time from the last edge before that instant to it (0: not known)");
inline constexpr SignalDef kEdgeAfter =
    field("edge_after", 54, 10, "us", "1 + time from that instant to the first edge after it (0: not known)");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kTickInstant, &kTickStep, &kAge, &kEdgeBefore, &kEdgeAfter};
inline constexpr std::int32_t kStepUnknown = -128;
inline constexpr std::uint32_t kMaxAge = 15U;
}  // namespace tel_edges

namespace fsw_event {
inline constexpr SignalDef kCode = field("code", 8, 8, "", "what happened",
                                         "1 \"band_low\" 2 \"band_high\" 3 \"fault_latched\" 4 \"fault_cleared\" "
                                         "5 \"wheel_silent\" 6 \"wheel_restarted\" 7 \"bus_error\" 8 \"rx_overflow\" "
                                         "9 \"config_refused\" 10 \"config_applied\" 11 \"wheel_back\"");
inline constexpr SignalDef kSampleIndex = rolling("sample_index", 16, 32, "", "sample at which it happened");
inline constexpr SignalDef kDetail =
    field("detail", 48, 16, "", "code-specific: the count, the error class, the refusal reason");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kCode, &kSampleIndex, &kDetail};
}  // namespace fsw_event

namespace fsw_heartbeat {
inline constexpr SignalDef kState = field("state", 8, 8, "", "flight node state",
                                          "0 \"not_configured\" 1 \"running\" 2 \"fault_latched\" 3 \"wheel_silent\"");
inline constexpr SignalDef kTickTimingUs =
    field("tick_timing", 16, 16, "us", "tick-timing bound in the monitor's band");
inline constexpr SignalDef kMaxTickLateUs =
    field("max_tick_late", 32, 16, "us", "largest measured lateness of the sampling timer's wake-up");
inline constexpr SignalDef kUptimeS = rolling("uptime", 48, 16, "s", "time since the node started");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kState, &kTickTimingUs, &kMaxTickLateUs, &kUptimeS};
}  // namespace fsw_heartbeat

/// The configuration fields, shared by FswConfig (report) and CmdFswConfigure (request).
namespace config_fields {
inline constexpr SignalDef kPulsesPerRev = field("pulses_per_rev", 8, 16, "", "P");
inline constexpr SignalDef kSamplePeriodUs = field("sample_period", 24, 24, "us", "Ts");
inline constexpr SignalDef kWindow = field("window", 48, 8, "", "Navg");
inline constexpr SignalDef kThetaE =
    scaled("theta_e", 56, 8, false, "0.1", "deg", "misplacement bound theta_e (0: ideal tacho model)");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kPulsesPerRev, &kSamplePeriodUs, &kWindow, &kThetaE};
}  // namespace config_fields

// ---- commands ----
namespace cmd_wheel_speed {
inline constexpr SignalDef kRpm = scaled("speed", 8, 32, true, kRpmQ16, "rpm", "target wheel speed, RpmQ16");
inline constexpr SignalDef kRamp = field("ramp", 40, 16, "rpm/s", "how fast to get there (0: at once)");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kRpm, &kRamp};
}  // namespace cmd_wheel_speed

namespace cmd_wheel_effect {
inline constexpr SignalDef kEffect = field("effect", 8, 8, "", "effect to inject",
                                           "0 \"none\" 1 \"missed_pulses\" 2 \"spurious_pulses\" 3 \"dead_pulse\" "
                                           "4 \"stuck_counter\" 5 \"theta_e\" 6 \"silent\" 7 \"restart\"");
inline constexpr SignalDef kParam = field("param", 16, 16, "",
                                          "missed/spurious: one every `param` edges; dead_pulse: pulse index; "
                                          "theta_e: millidegrees; others: unused");
inline constexpr SignalDef kDurationMs =
    field("duration", 32, 16, "ms", "how long it lasts (0: until cleared with effect none)");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kEffect, &kParam, &kDurationMs};
}  // namespace cmd_wheel_effect

namespace cmd_fsw_clear {
inline constexpr SignalDef kKey = field("key", 8, 8, "", "must be 0xC1 (a stray frame does not clear a fault)");
inline constexpr std::uint8_t kClearKey = 0xC1U;
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kKey};
}  // namespace cmd_fsw_clear

namespace cmd_ack {
inline constexpr SignalDef kCommand = field("command", 8, 8, "", "message code of the command answered");
inline constexpr SignalDef kResult =
    field("result", 16, 8, "",
          "0 accepted; 1 malformed; 2 not allowed now; 16 + n: configuration refused with core ConfigError n",
          "0 \"accepted\" 1 \"malformed\" 2 \"not_allowed\" 17 \"pulses_per_rev\" "
          "18 \"sample_period\" 19 \"window\" 20 \"counter_width\" 21 \"counter_too_narrow\" "
          "22 \"theta_e\" 23 \"max_rpm\" 24 \"accel\" 25 \"persistence\" 26 \"tick_timing\" "
          "27 \"count_speed\" 28 \"tacho_model\" 29 \"reference_source\"");
inline constexpr SignalDef kCmdSeq = rolling("command_seq", 24, 8, "", "sequence number of the command answered");
inline constexpr const SignalDef* kSignals[] = {&kSeq, &kCommand, &kResult, &kCmdSeq};
inline constexpr std::uint8_t kAccepted = 0U;
inline constexpr std::uint8_t kMalformed = 1U;
inline constexpr std::uint8_t kNotAllowed = 2U;
inline constexpr std::uint8_t kConfigRefusedBase = 16U;
}  // namespace cmd_ack

/// Every message of the protocol (the DBC lists them in this order).
inline constexpr MessageDef kMessages[] = {
    {Msg::FswEvent, kFswNode, "FSW_EVENT", 8, 0, Sender::Fsw, signalsOf(fsw_event::kSignals),
     "the monitor flagged, latched or cleared a fault, or the node saw a bus problem"},
    {Msg::WheelCounter, kWheelNode, "WHEEL_COUNTER", 8, 1, Sender::Wheel, signalsOf(wheel_counter::kSignals),
     "the tacho counter board: cumulative edges and the time of the last one (a lost frame loses nothing)"},
    {Msg::WheelEdges, kWheelNode, "WHEEL_EDGES", 8, 0, Sender::Wheel, signalsOf(wheel_edges::kSignals),
     "edge events: the wheel-clock time of every counted edge, one or two a frame (optional)"},
    {Msg::WheelHeartbeat, kWheelNode, "WHEEL_HEARTBEAT", 8, 1000, Sender::Wheel, signalsOf(wheel_heartbeat::kSignals),
     "wheel electronics alive"},
    {Msg::CmdWheelSpeed, kWheelNode, "CMD_WHEEL_SPEED", 8, 0, Sender::Ground, signalsOf(cmd_wheel_speed::kSignals),
     "set the (simulated) wheel's speed"},
    {Msg::CmdWheelEffect, kWheelNode, "CMD_WHEEL_EFFECT", 8, 0, Sender::Ground, signalsOf(cmd_wheel_effect::kSignals),
     "inject an effect into the simulated wheel"},
    {Msg::TelSample, kFswNode, "TEL_SAMPLE", 8, 100, Sender::Fsw, signalsOf(tel_sample::kSignals),
     "telemetry 1/10: the sample and its count (sent every Ts; 100 ms by default)"},
    {Msg::TelSpeed, kFswNode, "TEL_SPEED", 8, 100, Sender::Fsw, signalsOf(tel_speed::kSignals),
     "telemetry 2/10: the averaged speed"},
    {Msg::TelBand, kFswNode, "TEL_BAND", 8, 100, Sender::Fsw, signalsOf(tel_band::kSignals),
     "telemetry 3/10: the monitor's band"},
    {Msg::TelStatus, kFswNode, "TEL_STATUS", 8, 100, Sender::Fsw, signalsOf(tel_status::kSignals),
     "telemetry 4/10: status bits"},
    {Msg::TelCounters, kFswNode, "TEL_COUNTERS", 8, 100, Sender::Fsw, signalsOf(tel_counters::kSignals),
     "telemetry 5/10: node fault counters"},
    {Msg::TelFaults, kFswNode, "TEL_FAULTS", 8, 100, Sender::Fsw, signalsOf(tel_faults::kSignals),
     "telemetry 6/10: monitor violation totals and transmit drops"},
    {Msg::TelEstimate, kFswNode, "TEL_ESTIMATE", 8, 100, Sender::Fsw, signalsOf(tel_estimate::kSignals),
     "telemetry 7/10: the configured estimator's speed and the bound it claims (issue 11)"},
    {Msg::TelPulse, kFswNode, "TEL_PULSE", 8, 100, Sender::Fsw, signalsOf(tel_pulse::kSignals),
     "telemetry 8/10: pulse health (issue 11)"},
    {Msg::TelTiming, kFswNode, "TEL_TIMING", 8, 100, Sender::Fsw, signalsOf(tel_timing::kSignals),
     "telemetry 9/10: the instant the latched total refers to (the sample boundary as it happened)"},
    {Msg::TelEdges, kFswNode, "TEL_EDGES", 8, 100, Sender::Fsw, signalsOf(tel_edges::kSignals),
     "telemetry 10/10: an earlier tick on the wheel's clock and the exact count there"},
    {Msg::FswHeartbeat, kFswNode, "FSW_HEARTBEAT", 8, 1000, Sender::Fsw, signalsOf(fsw_heartbeat::kSignals),
     "flight node alive"},
    {Msg::FswConfig, kFswNode, "FSW_CONFIG", 8, 1000, Sender::Fsw, signalsOf(config_fields::kSignals),
     "the configuration in force (makes a recorded log self-describing)"},
    {Msg::CmdFswClearFault, kFswNode, "CMD_FSW_CLEAR_FAULT", 2, 0, Sender::Ground, signalsOf(cmd_fsw_clear::kSignals),
     "clear a latched fault"},
    {Msg::CmdFswConfigure, kFswNode, "CMD_FSW_CONFIGURE", 8, 0, Sender::Ground, signalsOf(config_fields::kSignals),
     "reconfigure the flight core; answered by CMD_ACK"},
    {Msg::CmdAck, kFswNode, "FSW_CMD_ACK", 4, 0, Sender::Fsw, signalsOf(cmd_ack::kSignals),
     "the flight node's answer to a command"},
    {Msg::CmdAck, kWheelNode, "WHEEL_CMD_ACK", 4, 0, Sender::Wheel, signalsOf(cmd_ack::kSignals),
     "the wheel's answer to a command"},
};

inline constexpr std::uint32_t kMessageCount = sizeof(kMessages) / sizeof(kMessages[0]);

/// Every message's signals follow one another from bit 0 in the order its list names them, and
/// end within its DLC: a signal's start bit is its list position's, so the start bits written in
/// the per-message tables above cannot drift from their lists (a compile error if they do).
constexpr bool laidOutInOrder(const MessageDef& m) {
  std::uint32_t next = 0U;
  for (const SignalDef* sig : m.signals) {
    if (sig->startBit != next) {
      return false;
    }
    next += sig->bits;
  }
  return next <= 8U * m.dlc;
}
constexpr bool everyMessageLaidOutInOrder() {
  for (const MessageDef& m : kMessages) {
    if (!laidOutInOrder(m)) {
      return false;
    }
  }
  return true;
}
static_assert(everyMessageLaidOutInOrder(), "a signal's start bit is not where its list order puts it");

/// Bits of tel_status node_flags.
namespace node_flag {
inline constexpr std::uint16_t kWheelSilent = 1U << 0;      ///< no wheel counter frame for > 10 cycles
inline constexpr std::uint16_t kWheelRestarted = 1U << 1;   ///< the wheel's counter or uptime went backwards
inline constexpr std::uint16_t kWheelSeqGap = 1U << 2;      ///< a wheel counter frame was lost since last sample
inline constexpr std::uint16_t kRxOverflow = 1U << 3;       ///< the socket dropped frames since last sample
inline constexpr std::uint16_t kBadFrame = 1U << 4;         ///< a bad frame arrived since last sample
inline constexpr std::uint16_t kBusErrorPassive = 1U << 5;  ///< the controller reported error-passive
inline constexpr std::uint16_t kBusOff = 1U << 6;           ///< the controller reported bus-off
inline constexpr std::uint16_t kRealtime = 1U << 7;         ///< the sampling task runs SCHED_FIFO
inline constexpr std::uint16_t kTxDropped = 1U << 8;        ///< a frame could not be sent since last sample
inline constexpr std::uint16_t kInterfaceDown = 1U << 9;    ///< the interface went down since last sample
/// The counter latched at this tick was older than the tick-timing bound (the wheel's last frame
/// arrived too long before the tick, or the timer woke late): the sample boundary is off by more
/// than the band allows for, so a band verdict on this sample or the next is not the tacho's.
inline constexpr std::uint16_t kTickTimingExceeded = 1U << 10;
/// TEL_TIMING of this sample holds the latched total's receive time and wheel-clock edge time
/// (clear before the first wheel frame, and after a wheel restart until its next frame).
inline constexpr std::uint16_t kBoundaryTimed = 1U << 11;
}  // namespace node_flag

/// The message definition for a received id, or nullptr (an unknown id).
const MessageDef* findMessage(std::uint32_t id);
const MessageDef& messageDef(Msg m, std::uint8_t node);

}  // namespace rwtacho::can
