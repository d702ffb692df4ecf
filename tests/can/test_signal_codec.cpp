// The table-driven signal codec and the protocol table's own consistency.
#include <cstdlib>
#include <gtest/gtest.h>
#include <set>
#include <string>

#include "rwtacho/can/signal_codec.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

TEST(ProtocolTable, SignalsFitTheirFramesAndDoNotOverlap) {
  for (const MessageDef& m : kMessages) {
    std::uint64_t used = 0U;
    for (const SignalDef* sig : m.signals) {
      const SignalDef& s = *sig;
      ASSERT_GE(s.bits, 1U) << m.name << "." << s.name;
      ASSERT_LE(s.bits, 32U) << m.name << "." << s.name;
      ASSERT_LE(s.startBit + s.bits, 8U * m.dlc) << m.name << "." << s.name << " beyond the DLC";
      const std::uint64_t mask = ((1ULL << s.bits) - 1U) << s.startBit;
      EXPECT_EQ(used & mask, 0U) << m.name << "." << s.name << " overlaps another signal";
      used |= mask;
      EXPECT_GT(std::strtod(s.factor, nullptr), 0.0) << m.name << "." << s.name;
    }
    ASSERT_GE(m.signals.count, 1U);
    EXPECT_EQ(m.signals.items[0], &kSeq) << m.name << ": byte 0 must be the sequence number";
  }
}

TEST(ProtocolTable, IdsAreUniqueStandardAndFoundAgain) {
  std::set<std::uint32_t> ids;
  for (const MessageDef& m : kMessages) {
    const std::uint32_t id = frameId(m.msg, m.node);
    EXPECT_LE(id, 0x7FFU) << m.name;
    EXPECT_TRUE(ids.insert(id).second) << m.name << " reuses id " << id;
    EXPECT_EQ(findMessage(id), &m) << m.name;
    EXPECT_EQ(&messageDef(m.msg, m.node), &m) << m.name;
  }
  EXPECT_EQ(findMessage(0x7FFU), nullptr);
}

TEST(SignalCodec, LittleEndianAtTheStatedBits) {
  hal::CanFrame f = makeFrame(messageDef(Msg::TelSample, kFswNode), 0xAB);
  EXPECT_EQ(f.id, 0x202U);
  EXPECT_EQ(f.dlc, 8U);
  EXPECT_TRUE(putUnsigned(f, tel_sample::kSampleIndex, 0x11223344U));
  EXPECT_TRUE(putUnsigned(f, tel_sample::kCount, 0x556677U));
  const std::array<std::uint8_t, 8> want{0xAB, 0x44, 0x33, 0x22, 0x11, 0x77, 0x66, 0x55};
  EXPECT_EQ(f.data, want);
  EXPECT_EQ(getUnsigned(f, tel_sample::kSampleIndex), 0x11223344U);
  EXPECT_EQ(getUnsigned(f, tel_sample::kCount), 0x556677U);
}

TEST(SignalCodec, SignedRoundTripsAtTheExtremes) {
  hal::CanFrame f = makeFrame(messageDef(Msg::TelSpeed, kFswNode), 0);
  for (std::int64_t v : {std::int64_t{INT32_MIN}, std::int64_t{-1}, std::int64_t{0}, std::int64_t{INT32_MAX}}) {
    EXPECT_TRUE(putSigned(f, tel_speed::kAvgSpeed, v));
    EXPECT_EQ(getSigned(f, tel_speed::kAvgSpeed), v);
  }
  EXPECT_EQ(f.data[0], 0U) << "neighbouring bits untouched";
}

TEST(SignalCodec, SaturatesTotalsAndWrapsCounters) {
  hal::CanFrame f = makeFrame(messageDef(Msg::TelSample, kFswNode), 0);
  EXPECT_FALSE(putUnsigned(f, tel_sample::kCount, 0x1000000U));  // 24-bit count
  EXPECT_EQ(getUnsigned(f, tel_sample::kCount), 0xFFFFFFU);
  hal::CanFrame w = makeFrame(messageDef(Msg::WheelCounter, kWheelNode), 0);
  EXPECT_FALSE(putUnsigned(w, wheel_counter::kLastEdgeUs, 0x1234567U));  // wraps mod 2^24
  EXPECT_EQ(getUnsigned(w, wheel_counter::kLastEdgeUs), 0x234567U);
  EXPECT_FALSE(putSigned(f, tel_sample::kCount, -5));  // negative into unsigned saturates at 0
  EXPECT_EQ(getUnsigned(f, tel_sample::kCount), 0U);
}

TEST(FrameCheck, NamesEachKindOfBadFrame) {
  const MessageDef* d = nullptr;
  hal::CanFrame f = makeFrame(messageDef(Msg::TelSample, kFswNode), 0);
  EXPECT_EQ(checkFrame(f, d), FrameCheck::Ok);
  EXPECT_NE(d, nullptr);
  hal::CanFrame shortF = f;
  shortF.dlc = 7;
  EXPECT_EQ(checkFrame(shortF, d), FrameCheck::WrongDlc);
  EXPECT_EQ(d, nullptr);
  hal::CanFrame unknown = f;
  unknown.id = 0x7FF;
  EXPECT_EQ(checkFrame(unknown, d), FrameCheck::UnknownId);
  hal::CanFrame ext = f;
  ext.extended = true;
  EXPECT_EQ(checkFrame(ext, d), FrameCheck::Extended);
  hal::CanFrame rtr = f;
  rtr.rtr = true;
  EXPECT_EQ(checkFrame(rtr, d), FrameCheck::Remote);
  hal::CanFrame err = f;
  err.error = true;
  EXPECT_EQ(checkFrame(err, d), FrameCheck::ErrorFrame);
  EXPECT_STREQ(frameCheckName(FrameCheck::WrongDlc), "wrong DLC");
}
