// Packing and unpacking of one signal in a classic CAN frame's payload, from the protocol
// table (can/protocol.hpp). Little-endian (Intel) bit order. No heap, no float.
#pragma once

#include <cstdint>

#include "rwtacho/can/protocol.hpp"
#include "rwtacho/hal/can_port.hpp"

namespace rwtacho::can {

/// Writes `value` into the signal's bits, wrapping or saturating to its range (SignalDef::overflow).
/// Returns false when the value did not fit (and was wrapped or clamped).
bool putSigned(hal::CanFrame& f, const SignalDef& s, std::int64_t value);
bool putUnsigned(hal::CanFrame& f, const SignalDef& s, std::uint64_t value);

/// The signal's raw value (sign-extended for signed signals).
std::int64_t getSigned(const hal::CanFrame& f, const SignalDef& s);
std::uint64_t getUnsigned(const hal::CanFrame& f, const SignalDef& s);

/// An empty frame of message `m` sent by/to `node`: id, dlc, zero payload, `seq` in byte 0.
hal::CanFrame makeFrame(const MessageDef& m, std::uint8_t seq);

/// Why a received frame is not a valid protocol frame.
enum class FrameCheck : std::uint8_t { Ok, UnknownId, WrongDlc, Remote, Extended, ErrorFrame };
const char* frameCheckName(FrameCheck c);
/// Checks a received frame against the table; on Ok, `def` names its message.
FrameCheck checkFrame(const hal::CanFrame& f, const MessageDef*& def);

}  // namespace rwtacho::can
