// The count log as the analysis' observations (include/rwtacho/analysis/log_observations.hpp):
// every sample carried in its order, the reference speed only where the log has one and it is
// wanted, P and Ts from the header or from the caller, and a header that lacks them said so.
#include <cstdint>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/analysis/log_observations.hpp"
#include "rwtacho/io/count_log.hpp"

namespace an = rwtacho::analysis;
namespace io = rwtacho::io;

namespace {

io::CountLog parsed(const std::string& text) {
  io::CountLog log;
  EXPECT_EQ(io::parseCountLog(text, "log.csv", log), "");
  return log;
}

// counts falling sample by sample: a conversion that sorted or reordered them would show
const char* const kWithRef =
    "# pulses_per_rev: 24\n"
    "# ts: 0.05\n"
    "# rig: bench 2\n"
    "t,count,ref_rpm,temp_c\n"
    "0.050000,9,451.5,20.1\n"
    "0.100000,7,433.25,20.2\n"
    "0.200000,4,301,20.3\n"
    "0.250000,0,0.5,20.4\n";

const char* const kNoRef =
    "# pulses_per_rev: 18\n"
    "# ts: 0.1\n"
    "t,count\n"
    "0.100000,3\n"
    "0.200000,2\n"
    "0.300000,1\n";

TEST(LogObservations, CarriesEverySampleInItsOrderWithTheHeadersPAndTs) {
  const io::CountLog log = parsed(kWithRef);
  an::Observations o;
  ASSERT_EQ(an::observationsFromLog(log, o), "");
  EXPECT_EQ(o.pulsesPerRev, 24);
  EXPECT_DOUBLE_EQ(o.tsSec, 0.05);
  EXPECT_EQ(o.t, (std::vector<double>{0.05, 0.1, 0.2, 0.25}));  // the gap at 0.15 s kept as it is
  EXPECT_EQ(o.counts, (std::vector<std::int64_t>{9, 7, 4, 0}));
  EXPECT_EQ(o.refRpm, (std::vector<double>{451.5, 433.25, 301.0, 0.5}));
  EXPECT_TRUE(o.hasRef());
  EXPECT_EQ(o.size(), 4U);
}

TEST(LogObservations, ALogWithoutRefRpmHasNoReference) {
  const io::CountLog log = parsed(kNoRef);
  an::Observations o;
  o.refRpm = {1.0};  // whatever was there before is replaced
  ASSERT_EQ(an::observationsFromLog(log, o), "");
  EXPECT_EQ(o.pulsesPerRev, 18);
  EXPECT_DOUBLE_EQ(o.tsSec, 0.1);
  EXPECT_EQ(o.counts, (std::vector<std::int64_t>{3, 2, 1}));
  EXPECT_FALSE(o.hasRef());
  EXPECT_EQ(o.size(), 3U);
}

TEST(LogObservations, TheCallersPAndTsAndAReferenceLeftOut) {
  // the CLI's --pulses-per-rev, --ts and --no-ref: the log's own header is not read
  const io::CountLog log = parsed(kWithRef);
  const an::Observations o = an::observationsFromLog(log, 12, 0.1, false);
  EXPECT_EQ(o.pulsesPerRev, 12);
  EXPECT_DOUBLE_EQ(o.tsSec, 0.1);
  EXPECT_EQ(o.t, log.t);
  EXPECT_EQ(o.counts, log.count);
  EXPECT_FALSE(o.hasRef());
  EXPECT_EQ(an::observationsFromLog(log, 24, 0.05, true).refRpm, log.refRpm);
}

TEST(LogObservations, AHeaderWithoutPOrTsIsSaid) {
  an::Observations o;
  const std::string noP = an::observationsFromLog(parsed("# ts: 0.1\nt,count\n0.1,3\n"), o);
  EXPECT_NE(noP.find("no '# pulses_per_rev: P' line"), std::string::npos) << noP;
  EXPECT_EQ(o.size(), 0U);
  const std::string noTs = an::observationsFromLog(parsed("# pulses_per_rev: 18\nt,count\n0.1,3\n"), o);
  EXPECT_NE(noTs.find("no '# ts: S' line"), std::string::npos) << noTs;
  EXPECT_EQ(o.size(), 0U);
}

TEST(LogObservations, AnEmptyLogBuiltInMemoryIsEmpty) {
  io::CountLog log;
  log.pulsesPerRev = 36;
  log.tsSec = 0.2;
  an::Observations o;
  ASSERT_EQ(an::observationsFromLog(log, o), "");
  EXPECT_EQ(o.pulsesPerRev, 36);
  EXPECT_EQ(o.size(), 0U);
  EXPECT_FALSE(o.hasRef());
}

}  // namespace
