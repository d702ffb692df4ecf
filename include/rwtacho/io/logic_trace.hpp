// One logic channel of a logic-analyzer capture, as the times of its level changes: what the
// capture readers (sigrok session, VCD) produce and the edge counter (io/edge_counter.hpp)
// turns into a count log. Times are whole ticks of the capture's own clock (one sample period
// of a sigrok capture, one $timescale unit of a VCD), so counting needs no rounding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rwtacho::io {

struct LogicTrace {
  std::string format;                 ///< "sigrok session" or "VCD"
  std::vector<std::string> channels;  ///< every logic channel of the capture, in its order
  std::string channel;                ///< the chosen one
  double tickSec = 0.0;               ///< one tick in seconds (1/samplerate, or the timescale)
  std::int64_t startTick = 0;         ///< the first instant the capture covers
  std::int64_t endTick = 0;           ///< the last instant the capture covers
  int initialLevel = -1;              ///< level at startTick: 0, 1, or -1 unknown
  /// Ticks at which the level became 1 (rising) or 0 (falling), increasing. A sigrok edge is
  /// stamped with the first sample at the new level; a VCD edge with the change's time.
  std::vector<std::int64_t> rising;
  std::vector<std::int64_t> falling;
  std::string description;  ///< e.g. "samplerate 1 MHz, 8 channels" (for the log header)
};

/// Finds `wanted` among `channels`: by exact name first, else as a 0-based index into the list;
/// "" picks the only channel of a one-channel capture.
/// Returns "" or an error that lists the channels the capture has.
std::string selectChannel(const std::vector<std::string>& channels, const std::string& wanted, std::size_t& index);

/// Reads the whole capture file at `path` into `bytes` (the readers parse it in memory).
/// Returns "" or an error naming the path (a directory, cannot open, read error).
std::string readCaptureBytes(const std::string& path, std::string& bytes);

}  // namespace rwtacho::io
