// Line-by-line reading (include/rwtacho/io/line_reader.hpp): the same lines from a string and
// from a file, every line end, the byte order mark, and the bound on a line's length.
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/io/line_reader.hpp"

namespace rwtacho::io {
namespace {

std::vector<std::string> lines(LineReader& r) {
  std::vector<std::string> out;
  std::string l;
  for (LineReader::Status s = r.next(l); s == LineReader::Status::Line; s = r.next(l)) {
    out.push_back(l);
  }
  return out;
}

std::vector<std::string> fromString(const std::string& text) {
  LineReader r(text);
  return lines(r);
}

std::vector<std::string> fromFile(const std::string& text) {
  std::FILE* f = std::tmpfile();
  EXPECT_NE(f, nullptr);
  std::fwrite(text.data(), 1, text.size(), f);
  std::rewind(f);
  LineReader r(f);
  auto out = lines(r);
  std::fclose(f);
  return out;
}

TEST(LineReader, EveryLineEndEndsALineInStringsAndFiles) {
  const std::string text =
      "\xEF\xBB\xBF"
      "a\r\nb\rc\n\nd";
  const std::vector<std::string> want{"a", "b", "c", "", "d"};
  EXPECT_EQ(fromString(text), want);
  EXPECT_EQ(fromFile(text), want);
}

TEST(LineReader, AByteOrderMarkOnlyAtTheStartAndOnlyWhole) {
  EXPECT_EQ(fromString("\xEF\xBBx\n"), (std::vector<std::string>{"\xEF\xBBx"}));
  EXPECT_EQ(fromString("x\n\xEF\xBB\xBF"), (std::vector<std::string>{"x", "\xEF\xBB\xBF"}));
  EXPECT_EQ(fromString("\xEF"), (std::vector<std::string>{"\xEF"}));
}

TEST(LineReader, EmptyTextHasNoLinesAndAFinalLineEndAddsNone) {
  EXPECT_TRUE(fromString("").empty());
  EXPECT_EQ(fromString("a\n"), (std::vector<std::string>{"a"}));
  EXPECT_EQ(fromString("a\r"), (std::vector<std::string>{"a"}));
}

TEST(LineReader, ALineLongerThanTheBoundStopsTheReader) {
  const std::string text = "ok\n" + std::string(LineReader::kMaxLineBytes + 1, 'x') + "\nafter\n";
  LineReader r(text);
  std::string l;
  EXPECT_EQ(r.next(l), LineReader::Status::Line);
  EXPECT_EQ(r.next(l), LineReader::Status::TooLong);
  EXPECT_LE(l.size(), LineReader::kMaxLineBytes);
  const std::string exact = std::string(LineReader::kMaxLineBytes, 'y') + "\n";
  LineReader r2(exact);
  EXPECT_EQ(r2.next(l), LineReader::Status::Line);
  EXPECT_EQ(l.size(), LineReader::kMaxLineBytes);
}

// A recording cut while its last line was written: the reader says which line had no end.
TEST(LineReader, SaysWhetherALineHadItsEnd) {
  const std::string text = "a\nb\r\nc";
  LineReader r(text);
  std::string l;
  ASSERT_EQ(r.next(l), LineReader::Status::Line);
  EXPECT_TRUE(r.lineEnded());
  ASSERT_EQ(r.next(l), LineReader::Status::Line);
  EXPECT_TRUE(r.lineEnded());
  ASSERT_EQ(r.next(l), LineReader::Status::Line);
  EXPECT_EQ(l, "c");
  EXPECT_FALSE(r.lineEnded());
}

}  // namespace
}  // namespace rwtacho::io
