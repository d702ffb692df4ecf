// Where each decoded telemetry sample's boundaries were, and which samples are counts per Ts:
// the step of decoding a candump log (can/candump_count_log.hpp) after the telemetry sets are
// read. Two placements:
//  - received (version 3, or asked for): each boundary at the tick's nominal instant plus
//    TEL_TIMING's offset (the receive time of the frame whose total was latched); a count whose
//    two boundaries are less than Ts/2 or more than 3 Ts/2 apart is left out;
//  - grid (version 4): each boundary at the tick's instant on the wheel's clock (a line fitted
//    through the instants the node took, TEL_EDGES), and each count corrected to exactly the
//    pulses between two such instants: the node says the count at its instant against the total
//    it latched, and how far the nearest edges were, so the count is known at any instant between
//    them; where the line's instant is beyond them, the boundary is the node's instant (t moved
//    by the difference); a count whose boundary is not known that way is left out, and so is one
//    that would start elsewhere than a reader of the log puts its start (the previous row's t,
//    or t - Ts after a gap: there both boundaries take one shift their edges allow, if any).
#pragma once

#include <cstdint>
#include <vector>

namespace rwtacho::can {

/// What one completed telemetry set says about its boundary (the end of its sample).
struct SetBoundary {
  std::uint8_t seq = 0U;        ///< the set's sequence number
  std::uint32_t rawIndex = 0U;  ///< TEL_SAMPLE sample_index
  std::uint64_t index = 0U;     ///< sample number (unwrapped)
  bool isRow = false;           ///< the set became a sample of the log (a valid single-period count)
  std::int64_t count = 0;       ///< the node's count of the sample
  bool timed = false;           ///< TEL_TIMING holds the boundary (version >= 3, node_flags bit 11)
  double offsetUs = 0.0;        ///< TEL_TIMING boundary_offset
  std::uint32_t edgeUs = 0U;    ///< TEL_TIMING boundary_edge_time: the latched total's last edge
  /// From a LATER set's TEL_EDGES (version 4): this set's tick on the wheel's clock as the node
  /// took it (mod 2^24 us), the count there minus this set's latched total (-128: not known),
  /// and the nearest edges before and after it (1 + us; 0: not known; 1023: at least 1022 us).
  bool hasInstant = false;
  std::uint32_t instantUs = 0U;
  std::int32_t step = -128;
  std::uint32_t beforeUs = 0U, afterUs = 0U;
};

enum class BoundaryMode : std::uint8_t {
  Auto,      ///< grid where the log's TEL_EDGES (version 4) know a count at an instant, received otherwise
  Received,  ///< always the receive-time placement (every count the node sent)
};

struct PlacedSamples {
  std::vector<char> keep;              ///< per row: kept
  std::vector<double> t;               ///< per row: its end boundary (s)
  std::vector<std::int64_t> count;     ///< per row: its count (corrected on the grid)
  bool grid = false;                   ///< the grid placement was used
  std::uint64_t boundariesTimed = 0U;  ///< rows placed by TEL_TIMING (received placement)
  std::uint64_t offPeriod = 0U;        ///< rows left out: boundaries too far from their ticks
  std::uint64_t boundariesExact = 0U;  ///< grid: boundaries whose count is exact at the instant
  std::uint64_t boundariesMoved = 0U;  ///< grid: of them, at the node's instant (off the line)
  std::uint64_t offGrid = 0U;          ///< grid: rows left out (a boundary not exact)
  std::uint64_t countsCorrected = 0U;  ///< grid: rows whose count differs from the node's
  /// grid: each boundary's instant is tick + llround(lineA + lineB * tick) on the wheel's clock
  /// (us, modulo 2^24: the bus's wheel times), tick = sample number * Ts in us
  double lineA = 0.0, lineB = 0.0;
  double clockOffsetUs = 0.0;  ///< grid: wheel clock - tick instant at the log's start, us
  double clockRatePpm = 0.0;   ///< grid: the wheel clock's rate against the ticks', ppm
};

/// Places the rows of `sets` (in log order; rows are the sets with isRow) with period `tsSec`.
PlacedSamples placeSamples(const std::vector<SetBoundary>& sets, double tsSec, BoundaryMode mode);

}  // namespace rwtacho::can
