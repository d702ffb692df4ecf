// The telemetry frames' bytes on the wire, pinned for known values: any change to the encoder
// (a refactor, a table edit) that moves a bit of a frame fails here.
#include <cstdio>
#include <gtest/gtest.h>
#include <string>

#include "rwtacho/can/telemetry_frames.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

namespace {
std::string hex(const hal::CanFrame& f) {
  char b[64];
  int n = std::snprintf(b, sizeof b, "%03X#", static_cast<unsigned>(f.id));
  for (unsigned i = 0; i < f.dlc; ++i) {
    n += std::snprintf(b + n, sizeof b - static_cast<std::size_t>(n), "%02X", f.data[i]);
  }
  return b;
}

core::TachoTelemetry known() {
  core::TachoTelemetry t{};
  t.sampleIndex = 0x89ABCDEFU;
  t.count = 0x123456U;
  t.periods = 2U;
  t.windowFill = 18U;
  t.avgSpeedRpmQ16 = -(3000 << 16) - 0x1234;
  t.bandLo = 0x123400U;
  t.bandHi = 0x1234FFU;
  t.consecutiveViolations = 7U;
  t.status = 0x07654321U;
  t.maxConsecutiveViolations = 300U;  // saturates at 255
  t.overrunTicks = 0xBEEFU;
  t.violationsLow = 70000U;  // saturates at 65535
  t.violationsHigh = 0x0102U;
  t.estSpeedRpmQ16 = (1500 << 16) + 0x0203;
  t.estUncertaintyQ16 = 0x0304050607ULL;  // saturates at 2^24 - 1
  t.missingPulses = 0x0A0BU;
  t.spuriousEdges = 0x7FFFFU;  // saturates at 65535
  t.droppedEdges = 0x12U;
  t.pulseFaultIndex = 0x155U;  // 10 bits: 01 0101 0101
  t.pulseFaultKind = 2U;
  t.estimatorKind = 1U;
  return t;
}
}  // namespace

// The first nine frames are version 3's (the first eight version 2's, the first six version 1's),
// byte for byte, but for TEL_SPEED.version (byte 7: 04).
TEST(TelemetryWire, FramesAreByteExact) {
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  // worked by hand: TEL_SAMPLE = seq 5A, sample_index EF CD AB 89 (LE), count 56 34 12;
  // TEL_SPEED avg -196 612 660 = 0xF447EDCC -> CC ED 47 F4, periods 02, fill 12, version 04;
  // saturations: max_consecutive 300 -> FF, violations_low 70000 -> FFFF, wheel_frames_lost -> FF
  encodeTelemetry(known(),
                  NodeCounters{0x0A0BU, 0x0C0DU, 0x1FFU, 0x33U, 0x0E0FU, 0x0405U, -0x12345, 0x1ABCDEFU, 300U,
                               0x1123456U, -2, 4U, 0x2BCU, 0x5000U},
                  0x5A, fr);
  EXPECT_EQ(hex(fr[0]), "202#5AEFCDAB89563412");
  EXPECT_EQ(hex(fr[1]), "212#5ACCED47F4021204");
  EXPECT_EQ(hex(fr[2]), "222#5A003412FF341207");
  EXPECT_EQ(hex(fr[3]), "232#5A214365070504FF");
  EXPECT_EQ(hex(fr[4]), "242#5AEFBE0B0A0D0CFF");
  EXPECT_EQ(hex(fr[5]), "252#5AFFFF02010F0E33");
  // TEL_ESTIMATE: est_speed 0x05DC0203 -> 03 02 DC 05, est_uncertainty saturated FF FF FF
  EXPECT_EQ(hex(fr[6]), "262#5A0302DC05FFFFFF");
  // TEL_PULSE: missing 0B 0A, spurious FF FF, dropped 12; bits 48..63 = index 0x155 | kind 2 << 10
  // | estimator 1 << 12 = 0x1955 -> 55 19
  EXPECT_EQ(hex(fr[7]), "272#5A0B0AFFFF125519");
  // TEL_TIMING: boundary_offset -0x12345 -> 0xFEDCBB -> BB DC FE, boundary_edge_time 0x1ABCDEF
  // wraps to AB CD EF -> EF CD AB, wheel_frames 300 saturated FF
  EXPECT_EQ(hex(fr[8]), "2A2#5ABBDCFEEFCDABFF");
  // TEL_EDGES: tick_instant 0x1123456 wraps to 56 34 12, tick_step -2 = FE; bits 40..63: age 4
  // (40..43), edge_before 0x2BC (44..53), edge_after 0x5000 saturated 0x3FF (54..63):
  // 4 | 0x2BC << 4 | 0x3FF << 14 = 0xFFEBC4 -> C4 EB FF
  EXPECT_EQ(hex(fr[9]), "2B2#5A563412FEC4EBFF");
}
