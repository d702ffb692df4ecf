// Telemetry frames: encoder and reassembler (can/telemetry_frames.hpp), both driven by the
// protocol table's TEL_* messages and one binding per signal.
#include "rwtacho/can/telemetry_frames.hpp"

#include <type_traits>

#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {
namespace {

/// Encodes and decodes the member `Field` of the part `Part` of a set (Part is the set itself
/// for its own members): signed members through the signed codec, unsigned ones the unsigned.
template <auto Part, auto Field>
struct Member {
  static auto& of(TelemetrySet& s) { return s.*Part.*Field; }
  static const auto& of(const TelemetrySet& s) { return s.*Part.*Field; }
  static void encode(hal::CanFrame& f, const SignalDef& sig, const TelemetrySet& s) {
    using T = std::remove_cv_t<std::remove_reference_t<decltype(of(s))>>;
    if constexpr (std::is_signed_v<T>) {
      (void)putSigned(f, sig, static_cast<std::int64_t>(of(s)));
    } else {
      (void)putUnsigned(f, sig, static_cast<std::uint64_t>(of(s)));
    }
  }
  static void decode(const hal::CanFrame& f, const SignalDef& sig, TelemetrySet& s) {
    using T = std::remove_reference_t<decltype(of(s))>;
    if constexpr (std::is_signed_v<T>) {
      of(s) = static_cast<T>(getSigned(f, sig));
    } else {
      of(s) = static_cast<T>(getUnsigned(f, sig));
    }
  }
};

template <auto Field>
struct Own {  // a member of the set itself
  static void encode(hal::CanFrame& f, const SignalDef& sig, const TelemetrySet& s) {
    (void)putUnsigned(f, sig, s.*Field);
  }
  static void decode(const hal::CanFrame& f, const SignalDef& sig, TelemetrySet& s) {
    s.*Field = static_cast<std::remove_reference_t<decltype(s.*Field)>>(getUnsigned(f, sig));
  }
};

template <typename M>
constexpr TelemetryBinding bind(const SignalDef& sig) {
  return {&sig, &M::encode, &M::decode};
}
template <auto Field>
using Tel = Member<&TelemetrySet::tel, Field>;
template <auto Field>
using Node = Member<&TelemetrySet::node, Field>;
using core::TachoTelemetry;

// One row per telemetry signal (the sequence number aside): which member it carries.
const TelemetryBinding kBindings[] = {
    bind<Tel<&TachoTelemetry::sampleIndex>>(tel_sample::kSampleIndex),
    bind<Tel<&TachoTelemetry::count>>(tel_sample::kCount),
    bind<Tel<&TachoTelemetry::avgSpeedRpmQ16>>(tel_speed::kAvgSpeed),
    bind<Tel<&TachoTelemetry::periods>>(tel_speed::kPeriods),
    bind<Tel<&TachoTelemetry::windowFill>>(tel_speed::kWindowFill),
    bind<Own<&TelemetrySet::version>>(tel_speed::kVersion),
    bind<Tel<&TachoTelemetry::bandLo>>(tel_band::kBandLo),
    bind<Tel<&TachoTelemetry::bandHi>>(tel_band::kBandHi),
    bind<Tel<&TachoTelemetry::consecutiveViolations>>(tel_band::kConsecutive),
    bind<Tel<&TachoTelemetry::status>>(tel_status::kStatus),
    bind<Node<&NodeCounters::nodeFlags>>(tel_status::kNodeFlags),
    bind<Tel<&TachoTelemetry::maxConsecutiveViolations>>(tel_status::kMaxConsecutive),
    bind<Tel<&TachoTelemetry::overrunTicks>>(tel_counters::kOverrunTicks),
    bind<Node<&NodeCounters::rxDropped>>(tel_counters::kRxDropped),
    bind<Node<&NodeCounters::badFrames>>(tel_counters::kBadFrames),
    bind<Node<&NodeCounters::wheelFramesLost>>(tel_counters::kWheelLost),
    bind<Tel<&TachoTelemetry::violationsLow>>(tel_faults::kViolationsLow),
    bind<Tel<&TachoTelemetry::violationsHigh>>(tel_faults::kViolationsHigh),
    bind<Node<&NodeCounters::txDropped>>(tel_faults::kTxDropped),
    bind<Node<&NodeCounters::wheelFramesDisordered>>(tel_faults::kWheelDisorder),
    bind<Tel<&TachoTelemetry::estSpeedRpmQ16>>(tel_estimate::kEstSpeed),
    bind<Tel<&TachoTelemetry::estUncertaintyQ16>>(tel_estimate::kEstUncertainty),
    bind<Tel<&TachoTelemetry::missingPulses>>(tel_pulse::kMissingPulses),
    bind<Tel<&TachoTelemetry::spuriousEdges>>(tel_pulse::kSpuriousEdges),
    bind<Tel<&TachoTelemetry::droppedEdges>>(tel_pulse::kDroppedEdges),
    bind<Tel<&TachoTelemetry::pulseFaultIndex>>(tel_pulse::kFaultIndex),
    bind<Tel<&TachoTelemetry::pulseFaultKind>>(tel_pulse::kFaultKind),
    bind<Tel<&TachoTelemetry::estimatorKind>>(tel_pulse::kEstimator),
    bind<Node<&NodeCounters::boundaryOffsetUs>>(tel_timing::kBoundaryOffset),
    bind<Node<&NodeCounters::boundaryEdgeUs>>(tel_timing::kBoundaryEdgeTime),
    bind<Node<&NodeCounters::wheelFrames>>(tel_timing::kWheelFrames),
    bind<Node<&NodeCounters::tickInstantUs>>(tel_edges::kTickInstant),
    bind<Node<&NodeCounters::tickStep>>(tel_edges::kTickStep),
    bind<Node<&NodeCounters::edgesAge>>(tel_edges::kAge),
    bind<Node<&NodeCounters::edgeBeforeUs>>(tel_edges::kEdgeBefore),
    bind<Node<&NodeCounters::edgeAfterUs>>(tel_edges::kEdgeAfter),
};

int partOf(Msg m) {
  for (std::uint32_t i = 0U; i < kTelemetryFrames; ++i) {
    if (kTelemetryParts[i] == m) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace

const Msg kTelemetryParts[kTelemetryFrames] = {Msg::TelSample,   Msg::TelSpeed,  Msg::TelBand,     Msg::TelStatus,
                                               Msg::TelCounters, Msg::TelFaults, Msg::TelEstimate, Msg::TelPulse,
                                               Msg::TelTiming,   Msg::TelEdges};

const TelemetryBinding* telemetryBinding(const SignalDef& s) {
  for (const TelemetryBinding& b : kBindings) {
    if (b.signal == &s) {
      return &b;
    }
  }
  return nullptr;
}

void encodeTelemetry(const core::TachoTelemetry& t, const NodeCounters& n, std::uint8_t seq,
                     std::array<hal::CanFrame, kTelemetryFrames>& out) {
  const TelemetrySet s{seq, kProtocolVersion, t, n};
  for (std::uint32_t i = 0U; i < kTelemetryFrames; ++i) {
    const MessageDef& def = messageDef(kTelemetryParts[i], kFswNode);
    out[i] = makeFrame(def, seq);
    for (const SignalDef* sig : def.signals) {
      if (const TelemetryBinding* b = telemetryBinding(*sig)) {
        b->encode(out[i], *sig, s);
      }
    }
  }
}

bool TelemetryAssembler::feed(const hal::CanFrame& f, const MessageDef& def, TelemetrySet& out) {
  const int part = partOf(def.msg);
  if (part < 0) {
    return false;
  }
  const std::uint8_t seq = f.data[0];
  if (!open_ && haveLast_ && seq == lastComplete_) {
    ++duplicateFrames_;  // a frame of the set just completed, again
    return false;
  }
  if (!open_ || seq != cur_.seq) {
    if (open_) {
      ++truncated_;
    }
    cur_ = TelemetrySet{};
    cur_.seq = seq;
    parts_ = 0U;
    open_ = true;
  }
  const auto bit = static_cast<std::uint16_t>(1U << static_cast<unsigned>(part));
  if ((parts_ & bit) != 0U) {
    ++duplicateFrames_;
    return false;
  }
  parts_ = static_cast<std::uint16_t>(parts_ | bit);
  for (const SignalDef* sig : def.signals) {
    if (const TelemetryBinding* b = telemetryBinding(*sig)) {
      b->decode(f, *sig, cur_);
    }
  }
  // a set is whole when every part its version has arrived (TEL_SPEED, part 2, says which)
  const bool versionKnown = (parts_ & 2U) != 0U;
  const std::uint32_t need = (1U << (versionKnown ? telemetryPartsOf(cur_.version) : kTelemetryFrames)) - 1U;
  if ((parts_ & need) != need) {
    return false;
  }
  open_ = false;
  haveLast_ = true;
  lastComplete_ = cur_.seq;
  ++complete_;
  sets_.accept(cur_.seq);
  out = cur_;
  return true;
}

}  // namespace rwtacho::can
