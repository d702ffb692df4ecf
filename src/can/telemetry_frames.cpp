// Telemetry frames: encoder and reassembler (can/telemetry_frames.hpp).
#include "rwtacho/can/telemetry_frames.hpp"

#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {

void encodeTelemetry(const core::TachoTelemetry& t, const NodeCounters& n, std::uint8_t seq,
                     std::array<hal::CanFrame, kTelemetryFrames>& out) {
  hal::CanFrame& a = out[0];
  a = makeFrame(messageDef(Msg::TelSample, kFswNode), seq);
  putUnsigned(a, tel_sample::kSampleIndex, t.sampleIndex);
  putUnsigned(a, tel_sample::kCount, t.count);
  hal::CanFrame& b = out[1];
  b = makeFrame(messageDef(Msg::TelSpeed, kFswNode), seq);
  putSigned(b, tel_speed::kAvgSpeed, t.avgSpeedRpmQ16);
  putUnsigned(b, tel_speed::kPeriods, t.periods);
  putUnsigned(b, tel_speed::kWindowFill, t.windowFill);
  putUnsigned(b, tel_speed::kVersion, kProtocolVersion);
  hal::CanFrame& c = out[2];
  c = makeFrame(messageDef(Msg::TelBand, kFswNode), seq);
  putUnsigned(c, tel_band::kBandLo, t.bandLo);
  putUnsigned(c, tel_band::kBandHi, t.bandHi);
  putUnsigned(c, tel_band::kConsecutive, t.consecutiveViolations);
  hal::CanFrame& d = out[3];
  d = makeFrame(messageDef(Msg::TelStatus, kFswNode), seq);
  putUnsigned(d, tel_status::kStatus, t.status);
  putUnsigned(d, tel_status::kNodeFlags, n.nodeFlags);
  putUnsigned(d, tel_status::kMaxConsecutive, t.maxConsecutiveViolations);
  hal::CanFrame& e = out[4];
  e = makeFrame(messageDef(Msg::TelCounters, kFswNode), seq);
  putUnsigned(e, tel_counters::kOverrunTicks, t.overrunTicks);
  putUnsigned(e, tel_counters::kRxDropped, n.rxDropped);
  putUnsigned(e, tel_counters::kBadFrames, n.badFrames);
  putUnsigned(e, tel_counters::kWheelLost, n.wheelFramesLost);
  hal::CanFrame& g = out[5];
  g = makeFrame(messageDef(Msg::TelFaults, kFswNode), seq);
  putUnsigned(g, tel_faults::kViolationsLow, t.violationsLow);
  putUnsigned(g, tel_faults::kViolationsHigh, t.violationsHigh);
  putUnsigned(g, tel_faults::kTxDropped, n.txDropped);
  putUnsigned(g, tel_faults::kWheelDisorder, n.wheelFramesDisordered);
}

namespace {
int partOf(Msg m) {
  switch (m) {
    case Msg::TelSample: return 0;
    case Msg::TelSpeed: return 1;
    case Msg::TelBand: return 2;
    case Msg::TelStatus: return 3;
    case Msg::TelCounters: return 4;
    case Msg::TelFaults: return 5;
    default: return -1;
  }
}

std::uint32_t u32(const hal::CanFrame& f, const SignalDef& s) { return static_cast<std::uint32_t>(getUnsigned(f, s)); }
std::uint8_t u8(const hal::CanFrame& f, const SignalDef& s) { return static_cast<std::uint8_t>(getUnsigned(f, s)); }
}  // namespace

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
  const std::uint8_t bit = static_cast<std::uint8_t>(1U << static_cast<unsigned>(part));
  if ((parts_ & bit) != 0U) {
    ++duplicateFrames_;
    return false;
  }
  parts_ = static_cast<std::uint8_t>(parts_ | bit);
  switch (def.msg) {
    case Msg::TelSample:
      cur_.sampleIndex = u32(f, tel_sample::kSampleIndex);
      cur_.count = u32(f, tel_sample::kCount);
      break;
    case Msg::TelSpeed:
      cur_.avgSpeedRpmQ16 = static_cast<std::int32_t>(getSigned(f, tel_speed::kAvgSpeed));
      cur_.periods = u8(f, tel_speed::kPeriods);
      cur_.windowFill = u8(f, tel_speed::kWindowFill);
      cur_.version = u8(f, tel_speed::kVersion);
      break;
    case Msg::TelBand:
      cur_.bandLo = u32(f, tel_band::kBandLo);
      cur_.bandHi = u32(f, tel_band::kBandHi);
      cur_.consecutiveViolations = u8(f, tel_band::kConsecutive);
      break;
    case Msg::TelStatus:
      cur_.status = u32(f, tel_status::kStatus);
      cur_.nodeFlags = static_cast<std::uint16_t>(getUnsigned(f, tel_status::kNodeFlags));
      cur_.maxConsecutiveViolations = u8(f, tel_status::kMaxConsecutive);
      break;
    case Msg::TelCounters:
      cur_.overrunTicks = u32(f, tel_counters::kOverrunTicks);
      cur_.rxDropped = u32(f, tel_counters::kRxDropped);
      cur_.badFrames = u32(f, tel_counters::kBadFrames);
      cur_.wheelFramesLost = u32(f, tel_counters::kWheelLost);
      break;
    default:  // TelFaults (partOf filtered the rest)
      cur_.violationsLow = u32(f, tel_faults::kViolationsLow);
      cur_.violationsHigh = u32(f, tel_faults::kViolationsHigh);
      cur_.txDropped = u32(f, tel_faults::kTxDropped);
      cur_.wheelFramesDisordered = u32(f, tel_faults::kWheelDisorder);
      break;
  }
  if (parts_ != 0x3FU) {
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
