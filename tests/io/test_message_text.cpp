// Input text quoted in error messages (include/rwtacho/io/message_text.hpp): one readable line of
// bounded length, whatever the input holds.
#include <gtest/gtest.h>
#include <string>

#include "rwtacho/io/message_text.hpp"

namespace rwtacho::io {
namespace {

TEST(MessageText, PrintableTextIsShownAsIs) { EXPECT_EQ(forMessage("0.1x"), "0.1x"); }

TEST(MessageText, ControlAndBinaryBytesAreEscaped) {
  EXPECT_EQ(forMessage(std::string("1\0z", 3)), "1\\x00z");
  EXPECT_EQ(forMessage("\x1b[2J\xff\\"), "\\x1B[2J\\xFF\\\\");
}

TEST(MessageText, LongTextIsCutWithItsLength) {
  const std::string m = forMessage(std::string(1000000, '7'));
  EXPECT_EQ(m, std::string(kMessageTextMax, '7') + "...(1000000 bytes)");
}

// An escaped byte takes four characters: 60 unprintable bytes made 240 (two of them in one
// message and it was no longer short). The cut counts what the message shows.
TEST(MessageText, EscapedTextIsCutToTheSameLength) {
  const std::string m = forMessage(std::string(1000, '\xb3'));
  EXPECT_LE(m.size(), kMessageTextMax + 20U) << m;
  EXPECT_EQ(m.rfind("\\xB3\\xB3", 0), 0U) << m;
  EXPECT_NE(m.find("...(1000 bytes)"), std::string::npos) << m;
  EXPECT_EQ(forMessage(std::string(kMessageTextMax / 4, '\x01')).find("..."), std::string::npos);
}

}  // namespace
}  // namespace rwtacho::io
