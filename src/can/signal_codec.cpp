// Bit packing of protocol signals (can/signal_codec.hpp).
#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {
namespace {

std::uint64_t payload(const hal::CanFrame& f) {
  std::uint64_t v = 0U;
  for (std::uint32_t i = 0U; i < 8U; ++i) {
    v |= static_cast<std::uint64_t>(f.data[i]) << (8U * i);
  }
  return v;
}

void setPayload(hal::CanFrame& f, std::uint64_t v) {
  for (std::uint32_t i = 0U; i < 8U; ++i) {
    f.data[i] = static_cast<std::uint8_t>(v >> (8U * i));
  }
}

std::uint64_t maskOf(const SignalDef& s) { return s.bits >= 64U ? ~0ULL : ((1ULL << s.bits) - 1ULL); }

void putRaw(hal::CanFrame& f, const SignalDef& s, std::uint64_t raw) {
  const std::uint64_t m = maskOf(s) << s.startBit;
  setPayload(f, (payload(f) & ~m) | ((raw << s.startBit) & m));
}

}  // namespace

bool putUnsigned(hal::CanFrame& f, const SignalDef& s, std::uint64_t value) {
  const std::uint64_t max = s.isSigned ? (maskOf(s) >> 1U) : maskOf(s);
  bool fits = value <= max;
  if (!fits && s.overflow == Overflow::Saturate) {
    value = max;
  }
  putRaw(f, s, value);
  return fits;
}

bool putSigned(hal::CanFrame& f, const SignalDef& s, std::int64_t value) {
  if (!s.isSigned) {
    if (value < 0) {
      if (s.overflow == Overflow::Saturate) {
        putRaw(f, s, 0U);
      } else {
        putRaw(f, s, static_cast<std::uint64_t>(value));
      }
      return false;
    }
    return putUnsigned(f, s, static_cast<std::uint64_t>(value));
  }
  const std::int64_t max = static_cast<std::int64_t>(maskOf(s) >> 1U);
  const std::int64_t min = -max - 1;
  bool fits = value >= min && value <= max;
  if (!fits && s.overflow == Overflow::Saturate) {
    value = value < min ? min : max;
  }
  putRaw(f, s, static_cast<std::uint64_t>(value));
  return fits;
}

std::uint64_t getUnsigned(const hal::CanFrame& f, const SignalDef& s) { return (payload(f) >> s.startBit) & maskOf(s); }

std::int64_t getSigned(const hal::CanFrame& f, const SignalDef& s) {
  const std::uint64_t raw = getUnsigned(f, s);
  if (!s.isSigned || s.bits >= 64U) {
    return static_cast<std::int64_t>(raw);
  }
  const std::uint64_t sign = 1ULL << (s.bits - 1U);
  return static_cast<std::int64_t>((raw ^ sign) - sign);
}

hal::CanFrame makeFrame(const MessageDef& m, std::uint8_t seq) {
  hal::CanFrame f{};
  f.id = frameId(m.msg, m.node);
  f.dlc = m.dlc;
  f.data[0] = seq;
  return f;
}

const char* frameCheckName(FrameCheck c) {
  switch (c) {
    case FrameCheck::Ok: return "ok";
    case FrameCheck::UnknownId: return "unknown id";
    case FrameCheck::WrongDlc: return "wrong DLC";
    case FrameCheck::Remote: return "remote frame";
    case FrameCheck::Extended: return "extended id";
    case FrameCheck::ErrorFrame: return "error frame";
  }
  return "?";
}

FrameCheck checkFrame(const hal::CanFrame& f, const MessageDef*& def) {
  def = nullptr;
  if (f.error) {
    return FrameCheck::ErrorFrame;
  }
  if (f.extended) {
    return FrameCheck::Extended;
  }
  const MessageDef* d = findMessage(f.id);
  if (d == nullptr) {
    return FrameCheck::UnknownId;
  }
  if (f.rtr) {
    return FrameCheck::Remote;
  }
  if (f.dlc != d->dlc) {
    return FrameCheck::WrongDlc;
  }
  def = d;
  return FrameCheck::Ok;
}

}  // namespace rwtacho::can
