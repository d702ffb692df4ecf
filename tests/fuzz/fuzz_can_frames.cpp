// libFuzzer target: the CAN frame decoders (can/signal_codec.hpp, can/telemetry_frames.hpp,
// can/sequence.hpp) on any sequence of frames, as a receiver meets them on a bus (wheel counter
// and heartbeat frames, the six telemetry frames of each sample, commands, foreign and broken
// frames). Each input is frames of 11 bytes: a message choice, a mangling byte, 8 data bytes, a
// flags byte. Properties:
//   * checkFrame accepts exactly the table's id and DLC, classic data frames only;
//   * every signal of an accepted frame decodes within its width and encodes back to the same
//     payload bits (decode -> encode is the identity, for signed and unsigned signals);
//   * the telemetry reassembler completes a set only from six frames it was fed with that set's
//     sequence number, each field as decoded from one of them; re-encoded (encodeTelemetry) and
//     reassembled again, the set is the same; its counters never exceed the frames fed;
//   * the sequence accounting of the wheel counter frames adds up.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "rwtacho/can/protocol.hpp"
#include "rwtacho/can/sequence.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"

namespace {

namespace can = rwtacho::can;
using rwtacho::hal::CanFrame;

constexpr std::size_t kFrameBytes = 11;

CanFrame frameFrom(const std::uint8_t* b) {
  CanFrame f{};
  const can::MessageDef& m = can::kMessages[b[0] % can::kMessageCount];
  f.id = can::frameId(m.msg, m.node);
  f.dlc = m.dlc;
  const std::uint8_t mangle = b[1];
  if ((mangle & 0xC0U) == 0xC0U) {
    f.id = static_cast<std::uint32_t>(((mangle & 0x07U) << 8U) | b[2]);  // any standard id
  }
  if ((mangle & 0x30U) == 0x30U) {
    f.dlc = static_cast<std::uint8_t>(mangle & 0x0FU);
  }
  const std::uint8_t flags = b[10];
  f.extended = (flags & 0x07U) == 0x01U;
  f.rtr = (flags & 0x07U) == 0x02U;
  f.error = (flags & 0x07U) == 0x03U;
  for (std::uint32_t i = 0; i < 8U; ++i) {
    f.data[i] = i < f.dlc ? b[2 + i] : 0U;  // bytes beyond the DLC are zero (hal::CanFrame)
  }
  return f;
}

void checkSignals(const CanFrame& f, const can::MessageDef& def) {
  for (std::uint32_t k = 0; k < def.signalCount; ++k) {
    const can::SignalDef& s = *def.signals[k];
    FUZZ_CHECK(s.bits >= 1U && s.bits <= 32U && s.startBit + s.bits <= 8U * def.dlc,
               std::string(def.name) + "." + s.name + " lies outside the frame");
    CanFrame g = f;
    if (s.isSigned) {
      const std::int64_t v = can::getSigned(f, s);
      const std::int64_t lim = std::int64_t{1} << (s.bits - 1U);
      FUZZ_CHECK(v >= -lim && v < lim, std::string(s.name) + " decodes outside its width");
      FUZZ_CHECK(can::putSigned(g, s, v), std::string(s.name) + ": a decoded value does not fit on encoding");
    } else {
      const std::uint64_t v = can::getUnsigned(f, s);
      FUZZ_CHECK(v < (std::uint64_t{1} << s.bits), std::string(s.name) + " decodes outside its width");
      FUZZ_CHECK(can::putUnsigned(g, s, v), std::string(s.name) + ": a decoded value does not fit on encoding");
    }
    FUZZ_CHECK(g.data == f.data, std::string(def.name) + "." + s.name + ": decode -> encode changed the payload");
  }
}

bool sameSet(const can::TelemetrySet& a, const can::TelemetrySet& b) {
  return a.seq == b.seq && a.sampleIndex == b.sampleIndex && a.count == b.count &&
         a.avgSpeedRpmQ16 == b.avgSpeedRpmQ16 && a.periods == b.periods && a.windowFill == b.windowFill &&
         a.bandLo == b.bandLo && a.bandHi == b.bandHi && a.consecutiveViolations == b.consecutiveViolations &&
         a.status == b.status && a.nodeFlags == b.nodeFlags &&
         a.maxConsecutiveViolations == b.maxConsecutiveViolations && a.overrunTicks == b.overrunTicks &&
         a.rxDropped == b.rxDropped && a.badFrames == b.badFrames && a.wheelFramesLost == b.wheelFramesLost &&
         a.violationsLow == b.violationsLow && a.violationsHigh == b.violationsHigh && a.txDropped == b.txDropped &&
         a.wheelFramesDisordered == b.wheelFramesDisordered;
}

/// The set as the frames' encoder would send it, reassembled by a fresh receiver.
can::TelemetrySet reencoded(const can::TelemetrySet& s) {
  rwtacho::core::TachoTelemetry t{};
  t.sampleIndex = s.sampleIndex;
  t.count = s.count;
  t.avgSpeedRpmQ16 = s.avgSpeedRpmQ16;
  t.periods = s.periods;
  t.windowFill = s.windowFill;
  t.bandLo = s.bandLo;
  t.bandHi = s.bandHi;
  t.consecutiveViolations = s.consecutiveViolations;
  t.status = s.status;
  t.maxConsecutiveViolations = s.maxConsecutiveViolations;
  t.overrunTicks = s.overrunTicks;
  t.violationsLow = s.violationsLow;
  t.violationsHigh = s.violationsHigh;
  const can::NodeCounters n{s.rxDropped, s.badFrames, s.wheelFramesLost, s.wheelFramesDisordered,
                            s.txDropped, s.nodeFlags};
  std::array<CanFrame, can::kTelemetryFrames> frames{};
  can::encodeTelemetry(t, n, s.seq, frames);
  can::TelemetryAssembler again;
  can::TelemetrySet out{};
  bool done = false;
  for (const CanFrame& f : frames) {
    const can::MessageDef* def = nullptr;
    FUZZ_CHECK(can::checkFrame(f, def) == can::FrameCheck::Ok, "the encoder made a frame the decoder refuses");
    done = again.feed(f, *def, out);
  }
  FUZZ_CHECK(done && again.complete() == 1U, "six encoded frames are not one set");
  return out;
}

/// A completed set's fields each come from a frame fed with its seq (decoded here on its own).
void checkFromFedFrames(const can::TelemetrySet& s, const std::vector<CanFrame>& fed) {
  bool have[6] = {};
  for (const CanFrame& f : fed) {
    if (f.data[0] != s.seq) {
      continue;
    }
    const can::MessageDef* def = nullptr;
    (void)can::checkFrame(f, def);
    const int part = static_cast<int>(def->msg) - static_cast<int>(can::Msg::TelSample);
    using namespace can;
    switch (def->msg) {
      case Msg::TelSample:
        have[part] |=
            getUnsigned(f, tel_sample::kSampleIndex) == s.sampleIndex && getUnsigned(f, tel_sample::kCount) == s.count;
        break;
      case Msg::TelSpeed:
        have[part] |= getSigned(f, tel_speed::kAvgSpeed) == s.avgSpeedRpmQ16 &&
                      getUnsigned(f, tel_speed::kPeriods) == s.periods &&
                      getUnsigned(f, tel_speed::kWindowFill) == s.windowFill &&
                      getUnsigned(f, tel_speed::kVersion) == s.version;
        break;
      case Msg::TelBand:
        have[part] |= getUnsigned(f, tel_band::kBandLo) == s.bandLo && getUnsigned(f, tel_band::kBandHi) == s.bandHi &&
                      getUnsigned(f, tel_band::kConsecutive) == s.consecutiveViolations;
        break;
      case Msg::TelStatus:
        have[part] |= getUnsigned(f, tel_status::kStatus) == s.status &&
                      getUnsigned(f, tel_status::kNodeFlags) == s.nodeFlags &&
                      getUnsigned(f, tel_status::kMaxConsecutive) == s.maxConsecutiveViolations;
        break;
      case Msg::TelCounters:
        have[part] |= getUnsigned(f, tel_counters::kOverrunTicks) == s.overrunTicks &&
                      getUnsigned(f, tel_counters::kRxDropped) == s.rxDropped &&
                      getUnsigned(f, tel_counters::kBadFrames) == s.badFrames &&
                      getUnsigned(f, tel_counters::kWheelLost) == s.wheelFramesLost;
        break;
      default:
        have[part] |= getUnsigned(f, tel_faults::kViolationsLow) == s.violationsLow &&
                      getUnsigned(f, tel_faults::kViolationsHigh) == s.violationsHigh &&
                      getUnsigned(f, tel_faults::kTxDropped) == s.txDropped &&
                      getUnsigned(f, tel_faults::kWheelDisorder) == s.wheelFramesDisordered;
        break;
    }
  }
  for (int p = 0; p < 6; ++p) {
    FUZZ_CHECK(have[p], "a completed set holds fields of part " + std::to_string(p + 1) +
                            " that no frame fed with its seq carried");
  }
}

bool isTel(can::Msg m) {
  return static_cast<int>(m) >= static_cast<int>(can::Msg::TelSample) &&
         static_cast<int>(m) <= static_cast<int>(can::Msg::TelFaults);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  can::TelemetryAssembler tel;
  can::SequenceTracker wheel;
  std::vector<CanFrame> fedTel;
  std::uint32_t telFrames = 0, wheelFrames = 0, sets = 0;
  for (std::size_t at = 0; at + kFrameBytes <= size; at += kFrameBytes) {
    const CanFrame f = frameFrom(data + at);
    const can::MessageDef* def = nullptr;
    const can::FrameCheck c = can::checkFrame(f, def);
    const can::MessageDef* known = can::findMessage(f.id);
    if (f.error || f.extended || f.rtr || known == nullptr || f.dlc != known->dlc) {
      FUZZ_CHECK(c != can::FrameCheck::Ok && def == nullptr, "a frame off the table was accepted");
      continue;
    }
    FUZZ_CHECK(c == can::FrameCheck::Ok && def == known, "a frame of the table was refused");
    checkSignals(f, *def);
    if (def->msg == can::Msg::WheelCounter) {
      ++wheelFrames;
      (void)wheel.accept(f.data[0]);
    }
    if (!isTel(def->msg)) {
      continue;
    }
    ++telFrames;
    fedTel.push_back(f);
    can::TelemetrySet s{};
    if (tel.feed(f, *def, s)) {
      ++sets;
      checkFromFedFrames(s, fedTel);
      can::TelemetrySet r = reencoded(s);
      FUZZ_CHECK(r.version == can::kProtocolVersion, "the encoder does not send the protocol version");
      r.version = s.version;
      FUZZ_CHECK(sameSet(r, s), "a set re-encoded and reassembled differs");
    }
  }
  FUZZ_CHECK(tel.complete() == sets, "complete() is not the sets returned");
  FUZZ_CHECK(6U * tel.complete() + tel.duplicateFrames() + tel.truncated() <= telFrames,
             "the reassembler counts more than the frames fed");
  FUZZ_CHECK(tel.sets().received() == sets, "set sequence accounting misses sets");
  FUZZ_CHECK(wheel.received() == wheelFrames, "wheel sequence accounting misses frames");
  FUZZ_CHECK(wheel.duplicates() + wheel.reordered() < wheelFrames || wheelFrames == 0U,
             "every wheel frame counted as disordered");
  return 0;
}
