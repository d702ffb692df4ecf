// The flight node's per-sample telemetry on the bus: ten frames (TEL_SAMPLE .. TEL_EDGES) that
// share one sequence number; the encoder from core::TachoTelemetry and the receiver's
// reassembler, which counts incomplete (truncated) sets, lost sets, duplicates and reordering.
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/can/protocol.hpp"
#include "rwtacho/can/sequence.hpp"
#include "rwtacho/core/telemetry.hpp"
#include "rwtacho/hal/can_port.hpp"

namespace rwtacho::can {

inline constexpr std::uint32_t kTelemetryFrames = 10U;
/// A version-1 set (recorded before TEL_ESTIMATE and TEL_PULSE) has only the first six parts.
inline constexpr std::uint32_t kTelemetryFramesV1 = 6U;
/// A version-2 set (recorded before TEL_TIMING) has the first eight.
inline constexpr std::uint32_t kTelemetryFramesV2 = 8U;
/// A version-3 set (recorded before TEL_EDGES) has the first nine.
inline constexpr std::uint32_t kTelemetryFramesV3 = 9U;
/// The parts a set of layout `version` has (0 and unknown future versions: all this one knows).
constexpr std::uint32_t telemetryPartsOf(std::uint8_t version) {
  return version == 1U   ? kTelemetryFramesV1
         : version == 2U ? kTelemetryFramesV2
         : version == 3U ? kTelemetryFramesV3
                         : kTelemetryFrames;
}

/// What the flight node adds to the core's telemetry (totals since start).
struct NodeCounters {
  std::uint32_t rxDropped;  ///< SO_RXQ_OVFL
  std::uint32_t badFrames;
  std::uint32_t wheelFramesLost;
  std::uint32_t wheelFramesDisordered;
  std::uint32_t txDropped;
  std::uint16_t nodeFlags;  ///< node_flag:: bits
  /// TEL_TIMING: receive time of the latched total's frame minus the tick's nominal instant, us
  std::int32_t boundaryOffsetUs;
  std::uint32_t boundaryEdgeUs;  ///< that frame's last_edge_time (wheel clock, mod 2^24 us)
  std::uint32_t wheelFrames;     ///< wheel counter frames received during the sample
  /// TEL_EDGES: the tick of the set `edgesAge` sets earlier on the wheel's clock (mod 2^24 us), the
  /// count there minus the total that tick latched (-128: not known), and the nearest edges on
  /// either side (1 + us, 0: not known)
  std::uint32_t tickInstantUs;
  std::int32_t tickStep;
  std::uint32_t edgesAge;
  std::uint32_t edgeBeforeUs;
  std::uint32_t edgeAfterUs;
};

/// One telemetry set as the bus carries it: the core's telemetry and the node's counters, each
/// field the protocol carries decoded in place (saturated to its signal's width; the core fields
/// the bus does not carry are 0). The encoder reads the same members the decoder writes: one
/// binding per signal (telemetry_frames.cpp), so the two cannot disagree.
struct TelemetrySet {
  std::uint8_t seq;
  std::uint8_t version;  ///< TEL_SPEED.version
  core::TachoTelemetry tel;
  NodeCounters node;
};

/// Where each telemetry signal's value lives in a TelemetrySet (a test checks that every signal
/// of every TEL_* message has exactly one).
struct TelemetryBinding {
  const SignalDef* signal;
  void (*encode)(hal::CanFrame&, const SignalDef&, const TelemetrySet&);
  void (*decode)(const hal::CanFrame&, const SignalDef&, TelemetrySet&);
};
/// The binding of `s`, or nullptr (not a telemetry signal, or the sequence number).
const TelemetryBinding* telemetryBinding(const SignalDef& s);
/// The TEL_* messages of one set, in sending order.
extern const Msg kTelemetryParts[kTelemetryFrames];

void encodeTelemetry(const core::TachoTelemetry& t, const NodeCounters& n, std::uint8_t seq,
                     std::array<hal::CanFrame, kTelemetryFrames>& out);

class TelemetryAssembler {
 public:
  /// Feeds one frame already checked (checkFrame) as a TEL_* message. Returns true when it
  /// completes a set, written to `out`. A set still incomplete when a frame of another seq
  /// arrives is dropped and counted as truncated.
  bool feed(const hal::CanFrame& f, const MessageDef& def, TelemetrySet& out);
  std::uint32_t complete() const { return complete_; }
  std::uint32_t truncated() const { return truncated_; }
  std::uint32_t duplicateFrames() const { return duplicateFrames_; }
  /// Sequence accounting of the completed sets (gaps = sets lost on the bus or truncated).
  const SequenceTracker& sets() const { return sets_; }

 private:
  TelemetrySet cur_{};
  std::uint16_t parts_ = 0U;  // bit i: TEL part i received for cur_.seq
  bool open_ = false;
  bool haveLast_ = false;
  std::uint8_t lastComplete_ = 0U;
  std::uint32_t complete_ = 0U;
  std::uint32_t truncated_ = 0U;
  std::uint32_t duplicateFrames_ = 0U;
  SequenceTracker sets_;
};

}  // namespace rwtacho::can
