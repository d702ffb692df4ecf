// Counting a capture's edges per sample into the count-log contract (io/count_log.hpp), the way
// the OBC counts the tacho line: sample boundaries b_n = start + phase + n Ts (n = 0 .. N, the
// last within the capture), and sample n (1 .. N) holds the chosen edges in (b_(n-1), b_n], logged
// at t = b_n. The comparison is done in the capture's own ticks, exactly when Ts and the phase
// are whole ticks; an edge on a boundary belongs to the sample that ends there.
#pragma once

#include <string>

#include "rwtacho/io/count_log.hpp"
#include "rwtacho/io/logic_trace.hpp"

namespace rwtacho::io {

enum class EdgePolarity { Rising, Falling, Both };

/// "rising", "falling", "both". False if none.
bool parseEdgePolarity(const std::string& text, EdgePolarity& out);
const char* edgePolarityName(EdgePolarity p);

struct EdgeCountOptions {
  double tsSec = 0.0;             ///< the sampling period
  double boundaryPhaseSec = 0.0;  ///< first boundary after the capture's start, 0 <= phase
  EdgePolarity polarity = EdgePolarity::Rising;
};

/// Fills `out` (ts and metadata set, pulses_per_rev not: a capture does not know it). Returns ""
/// or an error: a capture shorter than one sample, a channel without such edges.
std::string countEdges(const LogicTrace& trace, const EdgeCountOptions& opt, CountLog& out);

}  // namespace rwtacho::io
