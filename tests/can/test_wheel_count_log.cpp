// WHEEL_COUNTER frames -> a count log in the wheel's clock: exact where every edge's time is on
// the bus, edges spread over a gap only where frames carried several, restarts and bad input named.
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/wheel_count_log.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

namespace {
// A counter board sending every periodUs: the total of the edges up to each frame's instant and
// the time of the last one (both wrapped as on the wire).
// The first frame comes after the first edge (a board running before the recording started).
std::string board(const std::vector<std::uint64_t>& edgeUs, std::uint64_t periodUs, std::uint64_t untilUs,
                  std::uint32_t countBase = 0U, std::uint64_t timeBase = 0U) {
  std::string s;
  std::uint8_t seq = 0;
  std::size_t i = 0;
  std::uint64_t last = 0;
  for (std::uint64_t t = edgeUs[0] + periodUs / 2; t <= untilUs; t += periodUs) {
    while (i < edgeUs.size() && edgeUs[i] <= t) {
      last = edgeUs[i++];
    }
    hal::CanFrame f = makeFrame(messageDef(Msg::WheelCounter, kWheelNode), seq++);
    putUnsigned(f, wheel_counter::kEdgeCount, static_cast<std::uint32_t>(countBase + i));
    putUnsigned(f, wheel_counter::kLastEdgeUs, (last + timeBase) & 0xFFFFFFU);
    s += formatCandumpLine(f, 1700000000000000ULL + t, "vcan0") + "\n";
  }
  return s;
}

// Edges of a wheel at a constant pulse rate with a misplacement pattern (what the analysis must
// see), counted by hand in (t0 + (k-1) Ts, t0 + k Ts] with t0 the first frame's last edge.
std::vector<std::uint64_t> wheelEdges(std::uint64_t spacingUs, std::uint64_t n) {
  const std::int64_t pattern[6] = {0, 180, -240, 90, 0, -120};
  std::vector<std::uint64_t> e;
  for (std::uint64_t i = 1; i <= n; ++i) {
    e.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(1000 + i * spacingUs) + pattern[i % 6]));
  }
  return e;
}
}  // namespace

TEST(WheelCountLog, EveryEdgeTimedGivesTheExactCounts) {
  const auto edges = wheelEdges(3700, 3000);  // slower than the 1 ms frames: each edge's time is sent
  // the counter wraps at 2^32 and the edge time at 2^24 us (16.8 s) during the log
  const std::string text = board(edges, 1000, edges.back() + 5000, 0xFFFFF000U, 0xFFFFFFU - 2000000U);
  WheelLogOptions o;
  o.tsSec = 0.01;
  o.pulsesPerRev = 6;
  io::CountLog log;
  ASSERT_EQ(countLogFromWheelFrames(text, "bus.log", o, log), "");
  // the grid starts at the first frame's last edge: the first edge (no frame before it has one)
  const std::uint64_t t0 = edges[0];
  ASSERT_GT(log.size(), 1000U);
  for (std::size_t k = 1; k <= log.size(); ++k) {
    std::int64_t want = 0;
    for (std::uint64_t e : edges) {
      want += (e > t0 + (k - 1) * 10000 && e <= t0 + k * 10000) ? 1 : 0;
    }
    ASSERT_EQ(log.count[k - 1], want) << "sample " << k;
  }
  EXPECT_EQ(log.metadata["wheel_samples_interpolated"], "0");
  EXPECT_EQ(log.metadata["source"], "candump-wheel-counter");
  EXPECT_EQ(*log.pulsesPerRev, 6);
}

TEST(WheelCountLog, EdgesBetweenTwoTimedOnesAreSpreadOverTheGapAndCounted) {
  // edges 300 us apart, frames every 1 ms: most frames carry 3-4 edges, only the last one timed
  std::vector<std::uint64_t> edges;
  for (std::uint64_t i = 1; i <= 2000; ++i)
    edges.push_back(1000 + 300 * i);
  WheelLogOptions o;
  o.tsSec = 0.0105;
  o.pulsesPerRev = 18;
  io::CountLog log;
  ASSERT_EQ(countLogFromWheelFrames(board(edges, 1000, edges.back() + 1000), "bus.log", o, log), "");
  std::int64_t total = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_GE(log.count[k], 34) << k;  // 10.5 ms / 0.3 ms = 35, within the spread's one edge
    EXPECT_LE(log.count[k], 36) << k;
    total += log.count[k];
  }
  EXPECT_GT(std::stoul(log.metadata["wheel_samples_interpolated"]), log.size() / 2);
  EXPECT_LE(total, 2000);
}

TEST(WheelCountLog, ARestartIsNamedWithItsLine) {
  const auto edges = wheelEdges(3700, 100);
  std::string text = board(edges, 1000, 200000);
  text += board(edges, 1000, 30000);  // the board's counter from zero again
  WheelLogOptions o;
  o.tsSec = 0.01;
  o.pulsesPerRev = 6;
  io::CountLog log;
  const std::string err = countLogFromWheelFrames(text, "bus.log", o, log);
  EXPECT_NE(err.find("bus.log:"), std::string::npos) << err;
  EXPECT_NE(err.find("restarted"), std::string::npos) << err;
}

TEST(WheelCountLog, LostFramesLoseNoEdgeAndAreCounted) {
  const auto edges = wheelEdges(3700, 1000);
  const std::string all = board(edges, 1000, edges.back() + 2000);
  std::string thinned;
  std::size_t at = 0, n = 0;
  while (at < all.size()) {
    const std::size_t end = all.find('\n', at);
    if (++n % 7 != 0)
      thinned += all.substr(at, end - at + 1);  // every 7th frame lost
    at = end + 1;
  }
  WheelLogOptions o;
  o.tsSec = 0.02;
  o.pulsesPerRev = 6;
  io::CountLog whole, log;
  ASSERT_EQ(countLogFromWheelFrames(all, "a.log", o, whole), "");
  ASSERT_EQ(countLogFromWheelFrames(thinned, "b.log", o, log), "");
  EXPECT_GT(std::stoul(log.metadata["wheel_frames_lost"]), 100U);
  std::int64_t a = 0, b = 0;
  for (auto c : whole.count)
    a += c;
  for (auto c : log.count)
    b += c;
  EXPECT_EQ(a, b) << "a lost frame loses no edge: the next one carries the total";
}

TEST(WheelCountLog, MissingPulsesPerRevAndNoFramesAreClearErrors) {
  WheelLogOptions o;
  o.tsSec = 0.01;
  io::CountLog log;
  EXPECT_NE(countLogFromWheelFrames(board(wheelEdges(3700, 100), 1000, 400000), "bus.log", o, log)
                .find("pulses per revolution unknown"),
            std::string::npos);
  o.pulsesPerRev = 18;
  EXPECT_NE(countLogFromWheelFrames("(1.000000) vcan0 202#00\n", "bus.log", o, log).find("WHEEL_COUNTER"),
            std::string::npos);
  o.tsSec = 0.0;
  EXPECT_NE(countLogFromWheelFrames("", "bus.log", o, log).find("sampling period"), std::string::npos);
}

namespace {
// Edge events as rwtacho wheel --edge-events sends them: one or two edges a frame.
std::string edgeFrames(const std::vector<std::uint64_t>& edgeUs, std::size_t dropEvery = 0) {
  std::string s;
  std::uint8_t seq = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < edgeUs.size();) {
    hal::CanFrame f = makeFrame(messageDef(Msg::WheelEdges, kWheelNode), seq++);
    putUnsigned(f, wheel_edges::kFirstEdge, i + 1U);
    putUnsigned(f, wheel_edges::kEdgeTime, edgeUs[i] & 0xFFFFFFU);
    const bool pair = i + 1U < edgeUs.size() && i % 3U != 0U;  // some frames carry one edge
    if (pair)
      putUnsigned(f, wheel_edges::kNextDelta, edgeUs[i + 1U] - edgeUs[i] + 1U);
    i += pair ? 2U : 1U;
    if (dropEvery == 0 || ++n % dropEvery != 0)
      s += formatCandumpLine(f, 1700000000000000ULL + edgeUs[i - 1], "vcan0") + "\n";
  }
  return s;
}
}  // namespace

TEST(WheelCountLog, EdgeEventsTimeEveryEdgeEvenWhenFramesCarrySeveral) {
  // edges 300 us apart: the counter frames could time one in three; the edge events time all
  std::vector<std::uint64_t> edges;
  for (std::uint64_t i = 1; i <= 3000; ++i)
    edges.push_back(16700000 + 300 * i + (i % 5 == 0 ? 40 : 0));
  WheelLogOptions o;
  o.tsSec = 0.0105;
  o.pulsesPerRev = 5;
  io::CountLog log;
  ASSERT_EQ(countLogFromWheelFrames(board(edges, 1000, edges.back() + 1000) + edgeFrames(edges), "bus.log", o, log),
            "");
  EXPECT_EQ(log.metadata["source"], "candump-wheel-edges");
  EXPECT_EQ(log.metadata["wheel_samples_interpolated"], "0");
  const std::uint64_t t0 = edges[0];
  for (std::size_t k = 1; k <= log.size(); ++k) {
    std::int64_t want = 0;
    for (std::uint64_t e : edges)
      want += (e > t0 + (k - 1) * 10500 && e <= t0 + k * 10500) ? 1 : 0;
    ASSERT_EQ(log.count[k - 1], want) << "sample " << k;
  }
}

TEST(WheelCountLog, LostEdgeFramesAreCountedAndTheirEdgesSpread) {
  const auto edges = wheelEdges(3700, 2000);
  WheelLogOptions o;
  o.tsSec = 0.01;
  o.pulsesPerRev = 6;
  io::CountLog log;
  ASSERT_EQ(countLogFromWheelFrames(edgeFrames(edges, 10), "bus.log", o, log), "");
  EXPECT_GT(std::stoul(log.metadata["wheel_edges_of_lost_frames"]), 100U);
  EXPECT_GT(std::stoul(log.metadata["wheel_samples_interpolated"]), 0U);
  std::int64_t total = 0;
  for (auto c : log.count)
    total += c;
  EXPECT_LE(total, 2000);
  EXPECT_GE(total, 1990);  // every edge up to the last sample boundary, the lost ones included
}
