// candump -L lines: the format canplayer, python-can and Wireshark read; bad lines named.
#include <gtest/gtest.h>

#include "rwtacho/can/candump_log.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

TEST(CandumpLog, FormatsLikeCandump) {
  hal::CanFrame f{};
  f.id = 0x123;
  f.dlc = 4;
  f.data = {0xDE, 0xAD, 0xBE, 0xEF};
  EXPECT_EQ(formatCandumpLine(f, 1700000000123456ULL, "vcan0"), "(1700000000.123456) vcan0 123#DEADBEEF");
  f.extended = true;
  f.id = 0x1FFFFFFF;
  f.dlc = 0;
  EXPECT_EQ(formatCandumpLine(f, 5, "can1"), "(0.000005) can1 1FFFFFFF#");
  hal::CanFrame r{};
  r.id = 0x7FF;
  r.rtr = true;
  EXPECT_EQ(formatCandumpLine(r, 0, "vcan0"), "(0.000000) vcan0 7FF#R");
  hal::CanFrame e{};
  e.error = true;
  e.id = 0x4;
  e.dlc = 8;
  EXPECT_EQ(formatCandumpLine(e, 0, "vcan0"), "(0.000000) vcan0 20000004#0000000000000000");
}

TEST(CandumpLog, ParsesWhatItWritesAndWhatCandumpWrites) {
  CandumpRecord r;
  ASSERT_EQ(parseCandumpLine("(1797273333.870067) vcan0 123#DEADBEEF", r), "");
  EXPECT_EQ(r.timestampUs, 1797273333870067ULL);
  EXPECT_EQ(r.interface, "vcan0");
  EXPECT_EQ(r.frame.id, 0x123U);
  EXPECT_EQ(r.frame.dlc, 4U);
  EXPECT_EQ(r.frame.data[3], 0xEFU);
  ASSERT_EQ(parseCandumpLine("(1.5) can0 20000004#00", r), "");
  EXPECT_TRUE(r.frame.error);
  EXPECT_EQ(r.timestampUs, 1500000ULL);
  ASSERT_EQ(parseCandumpLine("(1.000000) vcan0 7FF#R", r), "");
  EXPECT_TRUE(r.frame.rtr);
  ASSERT_EQ(parseCandumpLine("(1.000000) vcan0 123##1DEADBEEF", r), "");
  EXPECT_TRUE(r.fd);
}

TEST(CandumpLog, NamesWhatIsWrong) {
  CandumpRecord r;
  EXPECT_NE(parseCandumpLine("vcan0 123#00", r).find("timestamp"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(1.0) vcan0 1234#00", r).find("3 hex digits"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(1.0) vcan0 123#0", r).find("odd"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(1.0) vcan0 123#000102030405060708", r).find("8 data bytes"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(1.0) vcan0 123#ZZ", r).find("hexadecimal"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(1.0) vcan0 800#00", r).find("7FF"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(1.0) vcan0", r), "");
}

TEST(CandumpLog, InterfaceNamesLettersAndDigitsOnly) {
  EXPECT_TRUE(isValidInterfaceName("vcan0"));
  EXPECT_FALSE(isValidInterfaceName("can-0"));
  EXPECT_FALSE(isValidInterfaceName(""));
  EXPECT_FALSE(isValidInterfaceName("a b"));
}

// Microseconds since 1970 in 64 bits reach the year 586 000; seconds beyond that wrapped
// around silently (found by fuzz_candump): now refused by name, the largest that fits read exactly.
TEST(CandumpLog, ATimestampBeyondSixtyFourBitMicrosecondsIsRefused) {
  CandumpRecord r;
  ASSERT_EQ(parseCandumpLine("(18446744073709.551615) vcan0 123#00", r), "");
  EXPECT_EQ(r.timestampUs, 18446744073709551615ULL);
  EXPECT_NE(parseCandumpLine("(18446744073709.551616) vcan0 123#00", r).find("timestamp"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(18446744073710.000000) vcan0 123#00", r).find("timestamp"), std::string::npos);
  EXPECT_NE(parseCandumpLine("(9999999999999999999.000000) vcan0 123#00", r).find("timestamp"), std::string::npos);
}
