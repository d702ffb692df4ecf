// CSV helpers (include/rwtacho/io/csv.hpp): line splitting and the (x, y) table reader used for
// speed profiles.
#include <fstream>
#include <gtest/gtest.h>
#include <string>

#include "rwtacho/io/csv.hpp"

namespace rwtacho::io {
namespace {

TEST(CsvSplit, TrimsFieldsAndKeepsEmptyOnes) {
  EXPECT_EQ(splitCsvLine(" a , b,,c \r"), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(splitCsvLine(""), (std::vector<std::string>{""}));
  EXPECT_EQ(splitCsvLine("x,"), (std::vector<std::string>{"x", ""}));
}

std::string file(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(CsvXyTable, ReadsAProfileWithHeaderCommentsAndCrlf) {
  std::vector<std::pair<double, double>> pts;
  const std::string p = file("xy.csv", "# speed profile\r\nt,rpm\r\n0,50\r\n\r\n1.5, 200\r\n3,120\r\n");
  ASSERT_EQ(readXyTable(p, pts, "t", "rpm"), "");
  EXPECT_EQ(pts, (std::vector<std::pair<double, double>>{{0, 50}, {1.5, 200}, {3, 120}}));
  ASSERT_EQ(readXyTable(file("xy2.csv", "0,50\n1,60\n"), pts, "t", "rpm"), "") << "header is optional";
  EXPECT_EQ(pts.size(), 2U);
}

TEST(CsvXyTable, MalformedTablesGiveFileLineMessage) {
  std::vector<std::pair<double, double>> pts;
  const std::pair<std::string, std::string> cases[] = {
      {"t,rpm\n0,50\n1,fast\n", ":3: expected two numbers 't,rpm', got '1,fast'"},
      {"t,rpm\n0,50\n1\n", ":3: expected two numbers 't,rpm', got '1'"},
      {"t,rpm\n1,50\n1,60\n", ":3: t must increase (1 after 1)"},
      {"t,rpm\n2,50\n1,60\n", ":3: t must increase (1 after 2)"},
      {"t,rpm\n0,50\nt,rpm\n", ":3: expected two numbers 't,rpm', got 't,rpm'"},
      {"0,nan\n", ":1: expected two numbers"},
  };
  int i = 0;
  for (const auto& [text, needle] : cases) {
    const std::string p = file("bad" + std::to_string(i++) + ".csv", text);
    const std::string err = readXyTable(p, pts, "t", "rpm");
    EXPECT_EQ(err.rfind(p + ":", 0), 0U) << err;
    EXPECT_NE(err.find(needle), std::string::npos) << "'" << err << "' should contain '" << needle << "'";
  }
  EXPECT_EQ(readXyTable(file("empty.csv", ""), pts, "t", "rpm"), ::testing::TempDir() + "/empty.csv: no data rows");
  EXPECT_EQ(readXyTable("/nonexistent.csv", pts, "t", "rpm"), "/nonexistent.csv: cannot open file");
}

}  // namespace
}  // namespace rwtacho::io
