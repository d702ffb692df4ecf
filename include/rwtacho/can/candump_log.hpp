// The candump -L log format, the one canplayer, python-can and Wireshark read:
//   (1700000000.123456) vcan0 123#DEADBEEF
// six decimals of seconds (the kernel's receive time, CLOCK_REALTIME), an interface name of
// letters and digits, the id in 3 hex digits (standard) or 8 (extended; the error-frame flag
// 0x20000000 marks error frames), '#', the data in hex pairs, or R for a remote frame.
// CAN FD lines (id##flags data) are recognised and reported apart, not decoded.
#pragma once

#include <cstdint>
#include <string>

#include "rwtacho/hal/can_port.hpp"
#include "rwtacho/io/line_reader.hpp"

namespace rwtacho::can {

inline constexpr std::uint32_t kCandumpErrFlag = 0x20000000U;

struct CandumpRecord {
  std::uint64_t timestampUs;  ///< microseconds since the Unix epoch
  std::string interface;
  hal::CanFrame frame;
  bool fd;  ///< a CAN FD line (frame left empty)
};

/// One log line for `frame` received at `timestampUs` (no newline). `iface` must be letters and
/// digits only (checked by the caller: isValidInterfaceName).
std::string formatCandumpLine(const hal::CanFrame& frame, std::uint64_t timestampUs, const char* iface);
bool isValidInterfaceName(const char* iface);

/// Parses one line. Returns "" or what is wrong with it.
std::string parseCandumpLine(const std::string& line, CandumpRecord& out);

/// True when the text looks like a candump -L log (its first non-empty line parses as one).
bool looksLikeCandump(const std::string& text);

/// The next line of a recording, streamed through `in` (io::LineReader: LF, CRLF or CR ends a
/// line, lines bounded to 1 MiB); `lineNo` counts it. False at the end, or with `err` set
/// ("NAME:LINE: line longer than ..." or "NAME: read error"). After true, in.lineEnded() says
/// whether the line had its end (false: the recording stopped inside it).
bool nextRecordingLine(io::LineReader& in, const std::string& name, std::string& line, std::uint64_t& lineNo,
                       std::string& err);

}  // namespace rwtacho::can
