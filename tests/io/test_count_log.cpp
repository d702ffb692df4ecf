// The count-log CSV contract (include/rwtacho/io/count_log.hpp): every malformed input gives
// "FILE:LINE: message" and never crashes; a written log reads back as it was.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "rwtacho/io/count_log.hpp"

namespace rwtacho::io {
namespace {

constexpr const char* kGood =
    "# pulses_per_rev: 18\n"
    "# ts: 0.1\n"
    "t,count,ref_rpm\n"
    "0.100000,1,50.000000\n"
    "0.200000,2,50.000000\n";

std::string parseError(const std::string& text) {
  CountLog log;
  return parseCountLog(text, "log.csv", log);
}

TEST(CountLogReader, ReadsTheContractExample) {
  CountLog log;
  ASSERT_EQ(parseCountLog(kGood, "log.csv", log), "");
  EXPECT_EQ(log.pulsesPerRev, 18);
  EXPECT_EQ(log.tsSec, 0.1);
  ASSERT_EQ(log.size(), 2U);
  EXPECT_EQ(log.t, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(log.count, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(log.refRpm, (std::vector<double>{50.0, 50.0}));
  EXPECT_TRUE(log.extraColumns.empty());
}

TEST(CountLogReader, RefRpmIsOptionalAndColumnsMayComeInAnyOrder) {
  CountLog log;
  ASSERT_EQ(parseCountLog("count,t\n3,0.1\n4,0.2\n", "x", log), "");
  EXPECT_FALSE(log.hasRef());
  EXPECT_EQ(log.count, (std::vector<std::int64_t>{3, 4}));
  EXPECT_EQ(log.t, (std::vector<double>{0.1, 0.2}));
  EXPECT_FALSE(log.pulsesPerRev.has_value());
}

TEST(CountLogReader, KeepsExtraColumnsMetadataAndComments) {
  CountLog log;
  ASSERT_EQ(parseCountLog("# pulses_per_rev: 18\n# ts: 0.1\n# wheel: FM-2\n# a plain comment\n"
                          "t,count,ref_rpm,core_status,note\n0.1,1,50,0x1f,ok\n# between rows\n0.2,2,50,,\n",
                          "x", log),
            "");
  EXPECT_EQ(log.metadata.at("wheel"), "FM-2");
  EXPECT_EQ(log.metadata.at("pulses_per_rev"), "18");
  EXPECT_EQ(log.extraColumns, (std::vector<std::string>{"core_status", "note"}));
  ASSERT_EQ(log.extra.size(), 2U);
  EXPECT_EQ(log.extra[0][0], 31.0);  // 0x1f read as a number too
  EXPECT_TRUE(std::isnan(log.extra[0][1]));
  EXPECT_TRUE(std::isnan(log.extra[1][0]));
  EXPECT_EQ(log.extraText[0], (std::vector<std::string>{"0x1f", ""}));
  EXPECT_EQ(log.extraText[1], (std::vector<std::string>{"ok", ""}));
}

TEST(CountLogReader, AcceptsCrlfAndCrLineEndsAndAByteOrderMark) {
  const std::string lf = kGood;
  std::string crlf;
  std::string cr;
  for (char c : lf) {
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    cr += c == '\n' ? '\r' : c;
  }
  for (const std::string& text : {crlf, cr, "\xEF\xBB\xBF" + lf, "\xEF\xBB\xBF" + crlf}) {
    CountLog log;
    ASSERT_EQ(parseCountLog(text, "x", log), "");
    EXPECT_EQ(log.pulsesPerRev, 18);
    EXPECT_EQ(log.count, (std::vector<std::int64_t>{1, 2}));
    EXPECT_EQ(log.refRpm, (std::vector<double>{50.0, 50.0}));
  }
  // line numbers count CRLF lines once
  EXPECT_EQ(parseError("t,count\r\n0.1,1\r\n0.2,x\r\n"), "log.csv:3: count 'x' is not a number");
}

struct Malformed {
  const char* what;
  std::string text;
  std::string error;  // exact message
};

TEST(CountLogReader, EveryMalformedInputGivesFileLineMessage) {
  const Malformed cases[] = {
      {"empty file", "", "log.csv: empty log: no column line 't,count[,ref_rpm]' and no data"},
      {"only comments", "# pulses_per_rev: 18\n# hello\n\n",
       "log.csv: empty log: no column line 't,count[,ref_rpm]' and no data"},
      {"no data rows", "t,count\n", "log.csv: no data rows after the column line"},
      {"missing count column", "t,ref_rpm\n0.1,50\n",
       "log.csv:1: the column line must name 't' and 'count' (got 't,ref_rpm')"},
      {"missing t column", "# ts: 0.1\ncount\n1\n",
       "log.csv:2: the column line must name 't' and 'count' (got 'count')"},
      {"wrong column names", "time,counts\n0.1,1\n",
       "log.csv:1: the column line must name 't' and 'count' (got 'time,counts')"},
      {"data before columns", "# ts: 0.1\n0.1,1\n",
       "log.csv:2: data before the column line; expected a line 't,count[,ref_rpm]' first"},
      {"duplicate column", "t,count,t\n0.1,1,0.1\n", "log.csv:1: column 't' appears twice in the column line"},
      {"empty column name", "t,count,,x\n0.1,1,2,3\n", "log.csv:1: empty column name in the column line 't,count,,x'"},
      {"non-numeric t", "t,count\n0.1,1\nabc,2\n", "log.csv:3: t 'abc' is not a number"},
      {"non-numeric count", "t,count\n0.1,one\n", "log.csv:2: count 'one' is not a number"},
      {"nan count", "t,count\n0.1,nan\n", "log.csv:2: count 'nan' is not a number"},
      {"infinite time", "t,count\ninf,1\n", "log.csv:2: t 'inf' is not a number"},
      {"non-numeric ref", "t,count,ref_rpm\n0.1,1,fast\n", "log.csv:2: ref_rpm 'fast' is not a number"},
      {"empty ref", "t,count,ref_rpm\n0.1,1,\n", "log.csv:2: ref_rpm '' is not a number"},
      {"empty count", "t,count\n0.1,\n", "log.csv:2: count '' is not a number"},
      {"negative count", "t,count\n0.1,-1\n", "log.csv:2: count -1 is negative"},
      {"fractional count", "t,count\n0.1,1.5\n", "log.csv:2: count 1.5 is not a whole number of pulses"},
      {"huge count", "t,count\n0.1,1e20\n", "log.csv:2: count 1e20 is too large (at most 9e15)"},
      {"equal times", "t,count\n0.1,1\n0.1,2\n", "log.csv:3: time does not increase (t=0.1 after 0.1)"},
      {"decreasing time", "t,count\n0.2,1\n0.1,2\n", "log.csv:3: time does not increase (t=0.1 after 0.2)"},
      {"ragged short row", "t,count,ref_rpm\n0.1,1,50\n0.2,2\n", "log.csv:3: expected 3 fields, got 2"},
      {"ragged long row", "t,count\n0.1,1,50\n", "log.csv:2: expected 2 fields, got 3"},
      {"trailing comma", "t,count\n0.1,1,\n", "log.csv:2: expected 2 fields, got 3"},
      {"bad pulses_per_rev", "# pulses_per_rev: eighteen\nt,count\n0.1,1\n",
       "log.csv:1: pulses_per_rev must be an integer 1..1024, got 'eighteen'"},
      {"zero pulses_per_rev", "# pulses_per_rev: 0\nt,count\n0.1,1\n",
       "log.csv:1: pulses_per_rev must be an integer 1..1024, got '0'"},
      {"fractional pulses_per_rev", "# pulses_per_rev: 18.5\nt,count\n0.1,1\n",
       "log.csv:1: pulses_per_rev must be an integer 1..1024, got '18.5'"},
      {"too many pulses", "# pulses_per_rev: 5000\nt,count\n0.1,1\n",
       "log.csv:1: pulses_per_rev must be an integer 1..1024, got '5000'"},
      {"empty pulses_per_rev", "# pulses_per_rev:\nt,count\n0.1,1\n",
       "log.csv:1: pulses_per_rev must be an integer 1..1024, got ''"},
      {"bad ts", "# pulses_per_rev: 18\n# ts: soon\nt,count\n0.1,1\n",
       "log.csv:2: ts must be a positive number of seconds, got 'soon'"},
      {"zero ts", "# ts: 0\nt,count\n0.1,1\n", "log.csv:1: ts must be a positive number of seconds, got '0'"},
      {"negative ts", "# ts: -0.1\nt,count\n0.1,1\n", "log.csv:1: ts must be a positive number of seconds, got '-0.1'"},
      {"ts twice", "# ts: 0.1\n# ts: 0.1\nt,count\n0.1,1\n", "log.csv:2: ts given twice (first on line 1)"},
      {"header without colon", "# pulses_per_rev 18\nt,count\n0.1,1\n",
       "log.csv:1: malformed header line '# pulses_per_rev 18': expected '# pulses_per_rev: VALUE'"},
      {"header with =", "# ts=0.1\nt,count\n0.1,1\n",
       "log.csv:1: malformed header line '# ts=0.1': expected '# ts: VALUE'"},
      {"header after columns", "t,count\n0.1,1\n# ts: 0.2\n0.2,1\n",
       "log.csv:3: header 'ts' after the column line (headers come first)"},
  };
  for (const Malformed& m : cases) {
    EXPECT_EQ(parseError(m.text), m.error) << m.what;
  }
}

TEST(CountLogReader, ProseCommentsAreNotHeaders) {
  CountLog log;
  ASSERT_EQ(parseCountLog("# ts were taken from the OBC clock\n# pulses_per_rev unknown\nt,count\n0.1,1\n", "x", log),
            "");
  EXPECT_FALSE(log.tsSec.has_value());
  EXPECT_FALSE(log.pulsesPerRev.has_value());
}

// Garbage never crashes the reader: random bytes, binary zeros, huge lines.
TEST(CountLogReader, ArbitraryBytesNeverCrash) {
  std::uint64_t x = 88172645463325252ULL;
  auto next = [&x] {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return x;
  };
  const std::string alphabet = "t,count\n\r#: 0123456789.-+eE,ref_rpm\x00\xff";
  for (int i = 0; i < 3000; ++i) {
    std::string text = (i % 3 == 0) ? std::string(kGood) : std::string();
    const std::size_t n = next() % 200;
    for (std::size_t k = 0; k < n; ++k) {
      text.insert(text.empty() ? 0 : next() % text.size(), 1, alphabet[next() % alphabet.size()]);
    }
    CountLog log;
    const std::string err = parseCountLog(text, "fuzz.csv", log);
    if (!err.empty()) {
      EXPECT_EQ(err.rfind("fuzz.csv:", 0), 0U) << err;
    } else {
      EXPECT_EQ(log.count.size(), log.t.size());
    }
  }
  EXPECT_NE(parseError(std::string(1'000'000, 'x')), "");
  EXPECT_NE(parseError(std::string("t,count\n") + std::string(100, '\0')), "");
}

// Reproducers (issue 12, found by tests/fuzz/fuzz_count_log): messages quoted raw input, so a
// NUL cut the message short on a terminal and a 1 MB field made a 1 MB message; a field with a
// NUL after a number was read as that number.
TEST(CountLogReader, ErrorsAreOneReadableLineWhateverTheInput) {
  for (const std::string& text :
       {std::string("t,count\n0.1,1\n") + std::string(30, '\0') + "0.2,2\n",
        std::string("t,count\n") + std::string(1'000'000, '9') + "x,1\n", std::string("t,count\n0.1,\x1b[2J\n"),
        std::string("# ts: \xff\xfe\nt,count\n0.1,1\n")}) {
    const std::string err = parseError(text);
    ASSERT_NE(err, "");
    EXPECT_LE(err.size(), 300U) << err.substr(0, 300);
    for (const char c : err) {
      EXPECT_TRUE(c >= 0x20 && c <= 0x7E) << "unprintable byte in: " << err;
    }
  }
  EXPECT_EQ(parseError(std::string("t,count\n0.1,1\0"
                                   "7\n",
                                   16)),
            "log.csv:2: contains a NUL byte: a binary file, not a count log (CSV text)");
}

TEST(CountLogReader, ALineOfMoreThanOneMebibyteIsRefusedByName) {
  EXPECT_EQ(parseError("t,count\n" + std::string((1U << 20) + 1U, '1') + "\n"),
            "log.csv:2: line longer than 1048576 bytes: not a count log (a binary file?)");
}

// Reproducer (issue 12): the duplicate-column check compared every pair of names, so a column
// line of 200000 names took minutes; with a set it is linear (this test runs in well under 1 s).
TEST(CountLogReader, AColumnLineWithManyNamesIsReadInLinearTime) {
  std::string cols = "t,count";
  std::string row = "0.1,1";
  for (int i = 0; i < 100000; ++i) {
    cols += ",c" + std::to_string(i);
    row += ",0";
  }
  CountLog log;
  ASSERT_EQ(parseCountLog(cols + "\n" + row + "\n", "log.csv", log), "");
  EXPECT_EQ(log.extraColumns.size(), 100000U);
}

TEST(CountLogReader, FileErrors) {
  CountLog log;
  EXPECT_EQ(readCountLog("/nonexistent/dir/log.csv", log), "/nonexistent/dir/log.csv: cannot open file");
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(readCountLog(dir, log), dir + ": is a directory, not a count log");
}

// ------------------------------------------------------------------------------ writer

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CountLogWriter, WritesTheContractFormat) {
  CountLog log;
  log.pulsesPerRev = 18;
  log.tsSec = 0.1;
  for (int n = 1; n <= 2; ++n) {
    log.t.push_back(n * 0.1);
    log.count.push_back(n);
    log.refRpm.push_back(50.0);
  }
  const std::string path = tempPath("contract.csv");
  ASSERT_EQ(writeCountLog(path, log), "");
  EXPECT_EQ(slurp(path),
            "# pulses_per_rev: 18\n# ts: 0.1\nt,count,ref_rpm\n0.100000,1,50.000000\n0.200000,2,50.000000\n");
}

TEST(CountLogWriter, RoundTripKeepsEverything) {
  CountLog log;
  log.pulsesPerRev = 24;
  log.tsSec = 0.125;
  log.metadata["counted_by"] = "rwtacho flight core (P=24)";
  log.metadata["pulses_per_rev"] = "24";
  log.extraColumns = {"sim_count", "core_status"};
  log.extra.assign(2, {});
  for (int n = 1; n <= 100; ++n) {
    log.t.push_back(n * 0.125);
    log.count.push_back((n * 7) % 5);
    log.refRpm.push_back(1234.5 + n * 0.25);
    log.extra[0].push_back(n);
    log.extra[1].push_back(n % 2 == 0 ? NAN : 0.5 * n);
  }
  const std::string path = tempPath("roundtrip.csv");
  ASSERT_EQ(writeCountLog(path, log), "");
  CountLog back;
  ASSERT_EQ(readCountLog(path, back), "");
  EXPECT_EQ(back.pulsesPerRev, 24);
  EXPECT_EQ(back.tsSec, 0.125);
  EXPECT_EQ(back.metadata.at("counted_by"), "rwtacho flight core (P=24)");
  EXPECT_EQ(back.count, log.count);
  EXPECT_EQ(back.t, log.t);  // multiples of 1/8 print exactly
  EXPECT_EQ(back.refRpm, log.refRpm);
  EXPECT_EQ(back.extraColumns, log.extraColumns);
  EXPECT_EQ(back.extra[0], log.extra[0]);
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(std::isnan(back.extra[1][i]), std::isnan(log.extra[1][i]));
  }
  // and the text read back writes the same file again, byte for byte
  const std::string again = tempPath("roundtrip2.csv");
  ASSERT_EQ(writeCountLog(again, back), "");
  EXPECT_EQ(slurp(again), slurp(path));
}

TEST(CountLogWriter, SmallSamplePeriodsKeepTimesIncreasing) {
  for (double ts : {1e-3, 2.5e-5, 1e-7, 3e-9}) {
    CountLog log;
    log.tsSec = ts;
    for (int n = 1; n <= 50; ++n) {
      log.t.push_back(n * ts);
      log.count.push_back(1);
    }
    const std::string path = tempPath("small_ts.csv");
    ASSERT_EQ(writeCountLog(path, log), "");
    CountLog back;
    ASSERT_EQ(readCountLog(path, back), "") << ts;
    for (std::size_t i = 0; i < log.size(); ++i) {
      ASSERT_NEAR(back.t[i], log.t[i], 1e-4 * ts) << ts;
    }
  }
  EXPECT_EQ(timeDecimals(0.1), 6);
  EXPECT_EQ(timeDecimals(0.125), 6);
  EXPECT_EQ(timeDecimals(0.01), 6);
  EXPECT_EQ(timeDecimals(1e-3), 7);
}

// Reproducer (issue 12, found by tests/fuzz/fuzz_count_log): times closer together than the
// writer's decimals (a log read from outside) were written equal, so the written log did not
// read back ("time does not increase").
TEST(CountLogWriter, TimesCloserThanTheDecimalsStillReadBackIncreasing) {
  CountLog in;
  ASSERT_EQ(parseCountLog("# ts: 0.1\nt,count\n0.1000001,1\n0.1000002,1\n0.2,3\n", "in.csv", in), "");
  const std::string path = tempPath("close_times.csv");
  ASSERT_EQ(writeCountLog(path, in), "");
  CountLog back;
  ASSERT_EQ(readCountLog(path, back), "");
  ASSERT_EQ(back.size(), 3U);
  EXPECT_NEAR(back.t[0], in.t[0], 1e-5);  // the contract's 6 decimals: within 1e-4 Ts
  EXPECT_EQ(back.t[1], in.t[1]);
  EXPECT_EQ(slurp(path), "# ts: 0.1\nt,count\n0.100000,1\n0.1000002,1\n0.200000,3\n");
}

TEST(CountLogWriter, FailedWriteLeavesTheExistingFileAlone) {
  const std::string path = tempPath("precious.csv");
  std::ofstream(path) << "recorded data\n";
  CountLog bad;  // inconsistent: a ref column shorter than the data
  bad.t = {0.1, 0.2};
  bad.count = {1, 2};
  bad.refRpm = {50.0};
  const std::string err = writeCountLog(path, bad);
  EXPECT_NE(err.find("ref_rpm has 1 values for 2 samples"), std::string::npos) << err;
  EXPECT_EQ(slurp(path), "recorded data\n");
  EXPECT_NE(writeCountLog("/nonexistent/dir/x.csv", bad).find("/nonexistent/dir/x.csv: cannot open for writing"),
            std::string::npos);
  EXPECT_EQ(writeCountLog(::testing::TempDir(), bad), ::testing::TempDir() + ": is a directory");
}

// A recorded regression trace (tests/data): the contract file the simulator wrote for the
// paper's Table 11 wheel, read back through the reader.
TEST(CountLogReader, RecordedTable11TraceReads) {
  CountLog log;
  ASSERT_EQ(readCountLog(std::string(RWTACHO_TEST_DATA_DIR) + "/table11_alternating_33rpm.csv", log), "");
  EXPECT_EQ(log.pulsesPerRev, 18);
  EXPECT_EQ(log.tsSec, 0.1);
  ASSERT_EQ(log.size(), 36U);
  for (std::size_t n = 0; n < log.size(); ++n) {
    EXPECT_EQ(log.count[n], n % 2 == 0 ? 2 : 0);
  }
}

}  // namespace
}  // namespace rwtacho::io
