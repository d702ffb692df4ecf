// Telemetry sets: encoder -> frames -> reassembler, and every bad frame sequence counted.
#include <gtest/gtest.h>

#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

namespace {
core::TachoTelemetry sample(std::uint32_t index, std::uint32_t count) {
  core::TachoTelemetry t{};
  t.sampleIndex = index;
  t.count = count;
  t.periods = 1;
  t.windowFill = 18;
  t.avgSpeedRpmQ16 = -(50 << 16) - 7;
  t.bandLo = count - 1;
  t.bandHi = count + 2;
  t.status = core::status::kCountValid | core::status::kFaultLatched;
  t.violationsLow = 70000;  // beyond 16 bits: saturates
  t.violationsHigh = 4;
  t.overrunTicks = 3;
  t.consecutiveViolations = 5;
  t.maxConsecutiveViolations = 300;  // saturates at 255
  t.estSpeedRpmQ16 = -(49 << 16) - 3;
  t.estUncertaintyQ16 = 40000;
  t.missingPulses = 2;
  t.spuriousEdges = 3;
  t.droppedEdges = 4;
  t.pulseFaultIndex = 17;
  t.pulseFaultKind = 1;
  t.estimatorKind = 1;
  return t;
}

struct Bus {
  TelemetryAssembler a;
  int sets = 0;
  TelemetrySet last{};
  void feed(const hal::CanFrame& f) {
    const MessageDef* d = nullptr;
    ASSERT_EQ(checkFrame(f, d), FrameCheck::Ok);
    if (a.feed(f, *d, last)) {
      ++sets;
    }
  }
};
}  // namespace

TEST(TelemetryFrames, RoundTripEveryField) {
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  encodeTelemetry(sample(77, 1234),
                  NodeCounters{11, 12, 13, 14, 15, 0x0209, -4321, 0xABCDEF, 3, 0x123456, -3, 7, 400, 1000}, 9, fr);
  Bus b;
  for (const auto& f : fr)
    b.feed(f);
  ASSERT_EQ(b.sets, 1);
  const TelemetrySet& s = b.last;
  EXPECT_EQ(s.seq, 9U);
  EXPECT_EQ(s.tel.sampleIndex, 77U);
  EXPECT_EQ(s.tel.count, 1234U);
  EXPECT_EQ(s.tel.avgSpeedRpmQ16, -(50 << 16) - 7);
  EXPECT_EQ(s.tel.periods, 1U);
  EXPECT_EQ(s.tel.windowFill, 18U);
  EXPECT_EQ(s.version, kProtocolVersion);
  EXPECT_EQ(s.tel.bandLo, 1233U);
  EXPECT_EQ(s.tel.bandHi, 1236U);
  EXPECT_EQ(s.tel.status, core::status::kCountValid | core::status::kFaultLatched);
  EXPECT_EQ(s.node.nodeFlags, 0x0209U);
  EXPECT_EQ(s.tel.violationsLow, 65535U);
  EXPECT_EQ(s.tel.violationsHigh, 4U);
  EXPECT_EQ(s.tel.overrunTicks, 3U);
  EXPECT_EQ(s.tel.consecutiveViolations, 5U);
  EXPECT_EQ(s.tel.maxConsecutiveViolations, 255U);
  EXPECT_EQ(s.node.rxDropped, 11U);
  EXPECT_EQ(s.node.badFrames, 12U);
  EXPECT_EQ(s.node.wheelFramesLost, 13U);
  EXPECT_EQ(s.node.wheelFramesDisordered, 14U);
  EXPECT_EQ(s.node.txDropped, 15U);
  EXPECT_EQ(s.tel.estSpeedRpmQ16, -(49 << 16) - 3);
  EXPECT_EQ(s.tel.estUncertaintyQ16, 40000U);
  EXPECT_EQ(s.tel.missingPulses, 2U);
  EXPECT_EQ(s.tel.spuriousEdges, 3U);
  EXPECT_EQ(s.tel.droppedEdges, 4U);
  EXPECT_EQ(s.tel.pulseFaultIndex, 17U);
  EXPECT_EQ(s.tel.pulseFaultKind, 1U);
  EXPECT_EQ(s.tel.estimatorKind, 1U);
  EXPECT_EQ(s.node.boundaryOffsetUs, -4321);
  EXPECT_EQ(s.node.boundaryEdgeUs, 0xABCDEFU);
  EXPECT_EQ(s.node.wheelFrames, 3U);
  EXPECT_EQ(s.node.tickInstantUs, 0x123456U);
  EXPECT_EQ(s.node.tickStep, -3);
  EXPECT_EQ(s.node.edgesAge, 7U);
  EXPECT_EQ(s.node.edgeBeforeUs, 400U);
  EXPECT_EQ(s.node.edgeAfterUs, 1000U);
}

// Every layout version a log may hold: a set is whole with exactly the parts its TEL_SPEED.version
// has (older logs still decode), and one short of them is truncated when the next set starts.
TEST(TelemetryFrames, EachVersionIsWholeWithItsOwnPartsOnly) {
  struct Case {
    std::uint8_t version;
    std::size_t partsSent;
    bool whole;
  };
  const Case cases[] = {
      {1U, kTelemetryFramesV1, true},
      {2U, kTelemetryFramesV1, false},
      {2U, kTelemetryFramesV2, true},
      {3U, kTelemetryFramesV2, false},
      {3U, kTelemetryFramesV3, true},
      {kProtocolVersion, kTelemetryFramesV3, false},
      {kProtocolVersion, kTelemetryFrames, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("version " + std::to_string(c.version) + ", " + std::to_string(c.partsSent) + " parts");
    std::array<hal::CanFrame, kTelemetryFrames> a{}, next{};
    encodeTelemetry(sample(8, 321), NodeCounters{1, 2, 3, 4, 5, 6, -7, 8, 9, 10, 11, 1, 12, 13}, 4, a);
    putUnsigned(a[1], tel_speed::kVersion, c.version);  // as a node of that version sent it
    encodeTelemetry(sample(9, 322), NodeCounters{}, 5, next);
    Bus b;
    for (std::size_t i = 0; i < c.partsSent; ++i)
      b.feed(a[i]);
    ASSERT_EQ(b.sets, c.whole ? 1 : 0);
    if (c.whole) {
      EXPECT_EQ(b.last.version, c.version);
      EXPECT_EQ(b.last.tel.count, 321U);
      EXPECT_EQ(b.last.tel.missingPulses, c.version >= 2U ? 2U : 0U) << "pulse health is version 2's";
      EXPECT_EQ(b.last.node.boundaryOffsetUs, c.version >= 3U ? -7 : 0) << "the boundary is version 3's";
      EXPECT_EQ(b.last.node.tickStep, c.version >= 4U ? 11 : 0) << "the tick's instant is version 4's";
    }
    for (const auto& f : next)
      b.feed(f);
    EXPECT_EQ(b.a.truncated(), c.whole ? 0U : 1U);
    EXPECT_EQ(b.last.tel.count, 322U);
  }
}

TEST(TelemetryFrames, OrderOfPartsDoesNotMatter) {
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  encodeTelemetry(sample(5, 100), NodeCounters{}, 1, fr);
  Bus b;
  for (int i = static_cast<int>(kTelemetryFrames) - 1; i >= 0; --i)
    b.feed(fr[static_cast<std::size_t>(i)]);
  EXPECT_EQ(b.sets, 1);
  EXPECT_EQ(b.last.tel.count, 100U);
}

TEST(TelemetryFrames, TruncatedSetIsCountedAndTheNextOneStillDecodes) {
  std::array<hal::CanFrame, kTelemetryFrames> a{}, c{};
  encodeTelemetry(sample(1, 10), NodeCounters{}, 1, a);
  encodeTelemetry(sample(2, 11), NodeCounters{}, 2, c);
  Bus b;
  for (int i = 0; i < 4; ++i)
    b.feed(a[static_cast<std::size_t>(i)]);  // parts 5 and 6 lost
  for (const auto& f : c)
    b.feed(f);
  EXPECT_EQ(b.sets, 1);
  EXPECT_EQ(b.last.tel.count, 11U);
  EXPECT_EQ(b.a.truncated(), 1U);
  EXPECT_EQ(b.a.complete(), 1U);
}

TEST(TelemetryFrames, LostSetsAndDuplicatesCountedApart) {
  Bus b;
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  for (std::uint8_t seq : {std::uint8_t{1}, std::uint8_t{2}, std::uint8_t{5}}) {  // 3 and 4 never sent
    encodeTelemetry(sample(seq, seq), NodeCounters{}, seq, fr);
    for (const auto& f : fr)
      b.feed(f);
  }
  b.feed(fr[2]);  // a repeated frame of set 5
  EXPECT_EQ(b.sets, 3);
  EXPECT_EQ(b.a.sets().lost(), 2U);
  EXPECT_EQ(b.a.duplicateFrames(), 1U);
  EXPECT_EQ(b.a.truncated(), 0U);
}

TEST(TelemetryFrames, EverySignalOfEveryPartHasExactlyOneBinding) {
  std::size_t bound = 0;
  for (Msg m : kTelemetryParts) {
    for (const SignalDef* sig : messageDef(m, kFswNode).signals) {
      if (sig == &kSeq) {
        EXPECT_EQ(telemetryBinding(*sig), nullptr) << "the sequence number is the set's, not a member";
        continue;
      }
      EXPECT_NE(telemetryBinding(*sig), nullptr) << messageDef(m, kFswNode).name << "." << sig->name << " unbound";
      ++bound;
    }
  }
  // a binding to a signal of no telemetry part would be one the loops never reach
  std::size_t all = 0;
  for (const MessageDef& d : kMessages) {
    for (const SignalDef* sig : d.signals) {
      all += telemetryBinding(*sig) != nullptr ? 1U : 0U;
    }
  }
  EXPECT_EQ(all, bound);
}
