// The wheel's own counter frames of a candump -L log (WHEEL_COUNTER: the cumulative edge count
// and the time of the last counted edge, in the wheel electronics' clock) turned into a count
// log on a sampling grid of the wheel's clock. The flight node's sampling ticks play no part, so
// the counts carry none of the node's tick timing (docs/can-bench.md): what the analysis sees is
// the tacho itself, as a counter board with a capture register measures it.
//
// With edge events in the log (WHEEL_EDGES, rwtacho wheel --edge-events) every edge's time is
// known and those are used. Else each counter frame whose count moved tells the exact time of its
// last edge. When it moved by more than
// one (edges closer than the counter period, or frames lost), the edges before the last are known
// only to lie between the two edge times; a sample boundary that falls in such a gap gets them
// spread evenly over it, and the log's metadata counts those samples (wheel_samples_interpolated).
#pragma once

#include <optional>
#include <string>

#include "rwtacho/io/count_log.hpp"
#include "rwtacho/io/line_reader.hpp"

namespace rwtacho::can {

struct WheelLogOptions {
  double tsSec = 0.0;               ///< sampling period of the count log, in the wheel's clock
  std::optional<int> pulsesPerRev;  ///< P; without it, the log's FSW_CONFIG frames say it
};

/// Decodes candump text (`name` for messages). Returns "" or "NAME[:LINE]: problem".
std::string countLogFromWheelFrames(const std::string& text, const std::string& name, const WheelLogOptions& opt,
                                    io::CountLog& out);
/// The same, streamed from `in` (a recording file: lines bounded as io::LineReader bounds them).
std::string countLogFromWheelFrames(io::LineReader& in, const std::string& name, const WheelLogOptions& opt,
                                    io::CountLog& out);

}  // namespace rwtacho::can
