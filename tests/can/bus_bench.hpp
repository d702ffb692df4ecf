// The bus of VM test 14 (tests/vm/14_telemetry_grid.sh: P 18, theta_e 1 deg, Ts 0.02 s, counter
// frames every 10 ms) as candump -L recorded it, made from an edge timeline of its own (not the
// simulator's): a wheel whose wake-ups are late now and then (a 30 ms stall about once in 2.5 s),
// frames received 80-400 us after them, and a flight node whose estimate of the wheel's clock is
// its own (can::WheelClock: the largest edge time - receive time seen, slewing down), so its tick
// instants wander off the line the decoder fits and some boundaries fall off it. TEL_EDGES is
// computed here from the true edge stamps (what the node's KnownEdges says when it has the edges).
// Used by test_candump_count_log.cpp and can_bus_bench (check_vm14_evidence.sh).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/protocol.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"
#include "rwtacho/can/wheel_clock.hpp"
#include "rwtacho/core/telemetry.hpp"

namespace rwtacho::can::test {

struct BusBench {
  static constexpr std::int64_t kTsUs = 20000, kFrameUs = 10000;
  static constexpr int kP = 18;
  double rpm = 611.0;
  std::int64_t wheelMinusNode = 16650000;  // the wheel's clock against the node's (wraps at 2^24 us)
  double firstEdgeUs = 2345.0;
  std::uint32_t seed = 1;
  std::vector<std::int64_t> edges;  // edge n (count n after it) at edges[n - 1], wheel clock, whole us cut down
  std::uint32_t rnd(std::uint32_t n) {
    seed = seed * 1664525U + 1013904223U;
    return (seed >> 8) % n;
  }
  /// Edges stamped before wheel-clock instant g (whole us).
  std::int64_t before(std::int64_t g) const { return std::lower_bound(edges.begin(), edges.end(), g) - edges.begin(); }
  /// Edges before real instant x (not whole: an edge stamped s happened in [s, s + 1)).
  std::int64_t beforeReal(double x) const {
    return std::lower_bound(edges.begin(), edges.end(), static_cast<std::int64_t>(std::ceil(x))) - edges.begin();
  }
  static std::uint32_t wrap(std::int64_t t) { return static_cast<std::uint32_t>(t & 0xFFFFFF); }
  static std::uint32_t dist(std::int64_t d) { return d >= 1022 ? 1023U : static_cast<std::uint32_t>(d + 1); }

  /// The candump -L log of `ticks` telemetry sets; `lost`: a set the recording does not have.
  std::string log(int ticks, int lost) {
    const double spacingUs = 60e6 / (rpm * kP);
    const double offsetsDeg[kP] = {0.7,  -0.9, 0.2,  0.95, -0.4,  -0.1, 0.6,  -0.75, 0.3,
                                   -0.5, 0.85, -0.2, 0.05, -0.95, 0.45, -0.6, 0.15,  0.8};
    edges.clear();
    const std::int64_t endUs = wheelMinusNode + (ticks + 20) * kTsUs;
    for (int n = 0;; ++n) {
      const double t =
          static_cast<double>(wheelMinusNode) + firstEdgeUs + (n + offsetsDeg[n % kP] / (360.0 / kP)) * spacingUs;
      if (t > static_cast<double>(endUs)) {
        break;
      }
      edges.push_back(static_cast<std::int64_t>(std::floor(t)));
    }
    // the wheel's frames: at each wake-up (node clock; late now and then, a stall of 30 ms once a
    // few seconds) its edge events then its counter frame, received some 80-400 us later
    struct Frame {
      std::int64_t rxUs, total, lastEdgeUs, wheelUs;
    };
    std::vector<Frame> frames;
    std::int64_t sentTotal = 0;
    for (std::int64_t w = 3000; w < (ticks + 10) * kTsUs; w += kFrameUs) {
      std::int64_t late = rnd(300);
      late += rnd(40) == 0 ? 2000 + rnd(6000) : 0;
      late += rnd(250) == 0 ? 30000 : 0;
      const std::int64_t wake = w + late;
      const std::int64_t total = before(wake + wheelMinusNode + 1);  // edges stamped up to the wake-up
      if (total == 0) {
        continue;
      }
      const std::int64_t rx = std::max(wake + 80 + rnd(320), frames.empty() ? 0 : frames.back().rxUs + 1);
      frames.push_back(Frame{rx, total, edges[static_cast<std::size_t>(total - 1)], wake + wheelMinusNode});
      sentTotal = total;
    }
    (void)sentTotal;
    // the node: at each tick (late by 20-600 us) the frames received so far, its clock estimate
    std::string out;
    hal::CanFrame cfg = makeFrame(messageDef(Msg::FswConfig, kFswNode), 0);
    putUnsigned(cfg, config_fields::kPulsesPerRev, kP);
    putUnsigned(cfg, config_fields::kSamplePeriodUs, kTsUs);
    putUnsigned(cfg, config_fields::kWindow, 8);
    putUnsigned(cfg, config_fields::kThetaE, 10);
    out += formatCandumpLine(cfg, 1000000, "vcan2") + "\n";
    WheelClock clock;
    struct Tick {
      bool valid;
      std::uint32_t instant;
      std::int64_t total;
    };
    std::vector<Tick> past;
    std::size_t next = 0;
    std::int64_t total = 0, lastTotal = -1, prevLatched = 0, latchedRx = 0;
    std::uint32_t lastEdge = 0;
    std::int64_t knownUpTo = 0;  // wheel clock: every edge up to here is known to the node
    for (int k = 1; k <= ticks; ++k) {
      const std::int64_t nominal = k * kTsUs;
      const std::int64_t at = nominal + 20 + rnd(580);
      for (; next < frames.size() && frames[next].rxUs <= at; ++next) {
        const Frame& f = frames[next];
        if (lastTotal >= 0 && f.total != lastTotal) {
          // its edge events (one frame per two edges: the first one's time) and its counter frame
          for (std::int64_t n = lastTotal + 1; n <= f.total; n += 2) {
            clock.observe(wrap(edges[static_cast<std::size_t>(n - 1)]), static_cast<std::uint64_t>(f.rxUs));
          }
          clock.observe(wrap(f.lastEdgeUs), static_cast<std::uint64_t>(f.rxUs));
        }
        lastTotal = total = f.total;
        lastEdge = wrap(f.lastEdgeUs);
        latchedRx = f.rxUs;
        knownUpTo = f.wheelUs;
      }
      past.push_back(Tick{lastTotal >= 0 && clock.known(), clock.toWheel(static_cast<std::uint64_t>(nominal)), total});
      core::TachoTelemetry t{};
      t.sampleIndex = static_cast<std::uint32_t>(k);
      t.count = static_cast<std::uint32_t>(total - prevLatched);
      t.periods = 1;
      t.status = k > 1 ? core::status::kCountValid : 0U;
      prevLatched = total;
      NodeCounters node{};
      node.nodeFlags = static_cast<std::uint16_t>(node_flag::kRealtime | node_flag::kBoundaryTimed);
      node.boundaryOffsetUs = static_cast<std::int32_t>(latchedRx - nominal);
      node.boundaryEdgeUs = lastEdge;
      node.wheelFrames = 2;
      node.edgesAge = 4;
      node.tickStep = -128;
      if (k > 4 && past[static_cast<std::size_t>(k - 5)].valid) {
        // TEL_EDGES: tick k - 4 at the node's instant, from the edges it knows by now
        const Tick& then = past[static_cast<std::size_t>(k - 5)];
        // unwrapped near the tick on the wheel's clock
        const std::int64_t near = wheelMinusNode + (k - 4) * kTsUs;
        std::int64_t g = static_cast<std::int64_t>(then.instant) + (near >> 24 << 24);
        g += g < near - (1 << 23) ? (1 << 24) : g >= near + (1 << 23) ? -(1 << 24) : 0;
        const std::int64_t n = before(g);
        node.tickInstantUs = then.instant;
        if (n >= 1 && static_cast<std::size_t>(n) < edges.size() && edges[static_cast<std::size_t>(n)] != g &&
            edges[static_cast<std::size_t>(n)] <= knownUpTo && std::llabs(n - then.total) <= 64) {
          node.tickStep = static_cast<std::int32_t>(n - then.total);
          node.edgeBeforeUs = dist(g - edges[static_cast<std::size_t>(n - 1)]);
          node.edgeAfterUs = dist(edges[static_cast<std::size_t>(n)] - g);
        }
      }
      std::array<hal::CanFrame, kTelemetryFrames> fr{};
      encodeTelemetry(t, node, static_cast<std::uint8_t>(k), fr);
      if (k == lost) {
        continue;
      }
      for (std::size_t i = 0; i < fr.size(); ++i) {
        out += formatCandumpLine(fr[i], static_cast<std::uint64_t>(1000000 + at + 10 * i), "vcan2") + "\n";
      }
    }
    return out;
  }
};
}  // namespace rwtacho::can::test
