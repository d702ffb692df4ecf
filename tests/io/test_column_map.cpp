// The column mapping of telemetry exports (io/column_map.hpp): names, units, a running counter,
// and the errors of a bad mapping or export.
#include <gtest/gtest.h>

#include "rwtacho/io/column_map.hpp"

using namespace rwtacho::io;

namespace {
std::string has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos ? "" : "'" + part + "' not in: " + text;
}
}  // namespace

TEST(ColumnMap, NamesAndUnitsAreConverted) {
  ColumnMapping m;
  ASSERT_EQ(parseColumnMapping("t=time_ms:ms,count=pulses,ref_rpm=speed:rad/s", m), "");
  const std::string text =
      "# export\ntemp;time_ms;pulses;speed\n21;100;3;10.471975511965978\n21;200;4;20.94395102393195\n";
  CountLog log;
  ASSERT_EQ(parseMappedLog(text, "x.csv", m, log), "");
  EXPECT_EQ(log.count, (std::vector<std::int64_t>{3, 4}));
  EXPECT_DOUBLE_EQ(log.t[1], 0.2);
  EXPECT_NEAR(log.refRpm[0], 100.0, 1e-9);  // 10.47 rad/s = 100 rpm
  EXPECT_NEAR(log.refRpm[1], 200.0, 1e-9);
}

TEST(ColumnMap, CumulativeCounterIsDifferenced) {
  ColumnMapping m;
  ASSERT_EQ(parseColumnMapping("t=time,count=total:cumulative", m), "");
  CountLog log;
  ASSERT_EQ(parseMappedLog("time,total\n0,1000\n0.1,1003\n0.2,1010\n", "x.csv", m, log), "");
  EXPECT_EQ(log.count, (std::vector<std::int64_t>{3, 7}));
  EXPECT_EQ(has(parseMappedLog("time,total\n0,1000\n0.1,999\n", "x.csv", m, log), "x.csv:3: the cumulative counter"),
            "");
}

TEST(ColumnMap, BadMappingsAreNamed) {
  ColumnMapping m;
  EXPECT_EQ(has(parseColumnMapping("t=a,count=b,speed=c", m), "unknown target 'speed'"), "");
  EXPECT_EQ(has(parseColumnMapping("t=a:hours,count=b", m), "unit 'hours' of t is not one of s, ms"), "");
  EXPECT_EQ(has(parseColumnMapping("t=a,t=b,count=c", m), "t is mapped twice"), "");
  EXPECT_EQ(has(parseColumnMapping("t=a", m), "t and count must both be mapped"), "");
  EXPECT_EQ(has(parseColumnMapping("t=a,count", m), "item 'count' is not TARGET=COLUMN[:UNIT]"), "");
}

TEST(ColumnMap, BadExportsAreNamed) {
  ColumnMapping m;
  ASSERT_EQ(parseColumnMapping("t=time,count=n", m), "");
  CountLog log;
  EXPECT_EQ(
      has(parseMappedLog("time,pulses\n0.1,3\n", "x.csv", m, log),
          "x.csv:1: no column 'n' (mapped to count) in the header line; the export's columns are 'time', 'pulses'"),
      "");
  EXPECT_EQ(
      has(parseMappedLog("time,n\n0.1,abc\n", "x.csv", m, log), "x.csv:2: column 'n' (count): 'abc' is not a number"),
      "");
  EXPECT_EQ(has(parseMappedLog("time,n\n0.1,2.5\n", "x.csv", m, log), "not a whole non-negative number"), "");
  EXPECT_EQ(has(parseMappedLog("time,n\n0.2,1\n0.1,1\n", "x.csv", m, log), "x.csv:3: time does not increase"), "");
  EXPECT_EQ(has(parseMappedLog("# nothing\n", "x.csv", m, log), "empty export"), "");
}

namespace {
bool printableLine(const std::string& s) {
  for (const char c : s) {
    if (c < 0x20 || c > 0x7E) {
      return false;
    }
  }
  return !s.empty();
}
}  // namespace

// fuzz_column_map (its first minute; corpus regress_unprintable_field): a field that is not a
// number was quoted raw, so a binary export put its bytes on the terminal. Every quoted piece of
// the export or the mapping is escaped and cut, and the list of the export's columns is cut too.
TEST(ColumnMap, ErrorsQuoteTheExportAsOnePrintableLine) {
  const std::string bin = std::string("\x1b[2J\0\xff", 5) + std::string(200, '\xb3');
  ColumnMapping m;
  ASSERT_EQ(parseColumnMapping("t=time,count=n", m), "");
  CountLog log;
  std::string err = parseMappedLog("time,n\n0.1,1\n0.2" + bin + ",2\n", "x.csv", m, log);
  EXPECT_TRUE(printableLine(err)) << err;
  EXPECT_EQ(has(err, "x.csv:3: column 'time' (t): '0.2\\x1B[2J\\x00\\xB3"), "");
  EXPECT_LE(err.size(), 200U) << err;
  std::string header = "time";
  for (int i = 0; i < 300; ++i) {
    header += "," + bin + std::to_string(i);
  }
  err = parseMappedLog(header + "\n0.1,1\n", "x.csv", m, log);
  EXPECT_TRUE(printableLine(err)) << err;
  EXPECT_EQ(has(err, "x.csv:1: no column 'n'"), "");
  EXPECT_EQ(has(err, "301 columns in all"), "");
  EXPECT_LE(err.size(), 600U) << err;
  for (const std::string& spec : {"t=time,count=n,ref_rpm=" + bin + ":" + bin, "t=time,count=n," + bin,
                                  "t=time," + bin + "=n", "t=time,count=n:" + bin}) {
    ColumnMapping bad;
    err = parseColumnMapping(spec, bad);
    EXPECT_TRUE(printableLine(err)) << err;
    EXPECT_LE(err.size(), 400U) << err;
  }
}

// A count beyond what a count log holds (1e300 pulses) became a negative count through the cast
// to a 64-bit integer (undefined behaviour); it is refused by name.
TEST(ColumnMap, ACountBeyondSixtyFourBitsIsRefused) {
  ColumnMapping m;
  ASSERT_EQ(parseColumnMapping("t=time,count=n", m), "");
  CountLog log;
  EXPECT_EQ(has(parseMappedLog("time,n\n0.1,1\n0.2,1e300\n", "x.csv", m, log), "x.csv:3: count from column 'n'"), "");
}
