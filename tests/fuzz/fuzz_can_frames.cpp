// libFuzzer target: the CAN frame decoders (can/signal_codec.hpp, can/telemetry_frames.hpp,
// can/sequence.hpp) on any sequence of frames, as a receiver meets them on a bus (wheel counter
// and heartbeat frames, the telemetry frames of each sample, commands, foreign and broken
// frames). Each input is frames of 11 bytes: a message choice, a mangling byte, 8 data bytes, a
// flags byte. Properties:
//   * checkFrame accepts exactly the table's id and DLC, classic data frames only;
//   * every signal of an accepted frame decodes within its width and encodes back to the same
//     payload bits (decode -> encode is the identity, for signed and unsigned signals);
//   * the telemetry reassembler completes a set only from the frames it was fed with that set's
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
  for (const can::SignalDef* sig : def.signals) {
    const can::SignalDef& s = *sig;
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

/// One part of a set, encoded from the set's members.
CanFrame encodedPart(const can::TelemetrySet& s, const can::MessageDef& def) {
  CanFrame f = can::makeFrame(def, s.seq);
  for (const can::SignalDef* sig : def.signals) {
    if (const can::TelemetryBinding* b = can::telemetryBinding(*sig)) {
      b->encode(f, *sig, s);
    }
  }
  return f;
}

/// Every member the bus carries, compared through the frames: two sets are the same when each
/// TEL_* signal encodes to the same raw bits from both (one loop over the protocol table).
bool sameSet(const can::TelemetrySet& a, const can::TelemetrySet& b) {
  if (a.seq != b.seq) {
    return false;
  }
  for (can::Msg m : can::kTelemetryParts) {
    const can::MessageDef& def = can::messageDef(m, can::kFswNode);
    for (const can::SignalDef* sig : def.signals) {
      const can::TelemetryBinding* bind = can::telemetryBinding(*sig);
      if (bind == nullptr) {
        continue;
      }
      CanFrame fa = can::makeFrame(def, 0U), fb = fa;
      bind->encode(fa, *sig, a);
      bind->encode(fb, *sig, b);
      if (fa.data != fb.data) {
        return false;
      }
    }
  }
  return true;
}

/// The set as the frames' encoder would send it, reassembled by a fresh receiver.
can::TelemetrySet reencoded(const can::TelemetrySet& s) {
  std::array<CanFrame, can::kTelemetryFrames> frames{};
  can::encodeTelemetry(s.tel, s.node, s.seq, frames);
  can::TelemetryAssembler again;
  can::TelemetrySet out{};
  bool done = false;
  for (const CanFrame& f : frames) {
    const can::MessageDef* def = nullptr;
    FUZZ_CHECK(can::checkFrame(f, def) == can::FrameCheck::Ok, "the encoder made a frame the decoder refuses");
    done = again.feed(f, *def, out);
  }
  FUZZ_CHECK(done && again.complete() == 1U, "the encoded frames are not one set");
  return out;
}

/// A completed set's fields each come from one frame fed with its seq: for each part, some fed
/// frame of that message decodes (alone, into an empty set) to the same signals as the set.
void checkFromFedFrames(const can::TelemetrySet& s, const std::vector<CanFrame>& fed) {
  bool have[can::kTelemetryFrames] = {};
  for (const CanFrame& f : fed) {
    if (f.data[0] != s.seq) {
      continue;
    }
    const can::MessageDef* def = nullptr;
    (void)can::checkFrame(f, def);
    std::size_t part = 0;
    while (can::kTelemetryParts[part] != def->msg) {
      ++part;
    }
    const CanFrame want = encodedPart(s, *def);
    bool same = true;
    for (const can::SignalDef* sig : def->signals) {
      same = same && can::getUnsigned(f, *sig) == can::getUnsigned(want, *sig);
    }
    have[part] = have[part] || same;
  }
  const std::size_t parts = can::telemetryPartsOf(s.version);
  for (std::size_t p = 0; p < parts; ++p) {
    FUZZ_CHECK(have[p], "a completed set holds fields of part " + std::to_string(p + 1) +
                            " that no frame fed with its seq carried");
  }
}

bool isTel(can::Msg m) {
  for (can::Msg p : can::kTelemetryParts) {
    if (p == m) {
      return true;
    }
  }
  return false;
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
  FUZZ_CHECK(can::kTelemetryFramesV1 * tel.complete() + tel.duplicateFrames() + tel.truncated() <= telFrames,
             "the reassembler counts more than the frames fed");
  FUZZ_CHECK(tel.sets().received() == sets, "set sequence accounting misses sets");
  FUZZ_CHECK(wheel.received() == wheelFrames, "wheel sequence accounting misses frames");
  FUZZ_CHECK(wheel.duplicates() + wheel.reordered() < wheelFrames || wheelFrames == 0U,
             "every wheel frame counted as disordered");
  return 0;
}
