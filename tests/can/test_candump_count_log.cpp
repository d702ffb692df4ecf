// A recorded bus log decoded into the count-log contract; losses counted, bad input named.
#include <gtest/gtest.h>

#include "rwtacho/can/candump_count_log.hpp"
#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"

using namespace rwtacho;
using namespace rwtacho::can;

namespace {
std::string configLine(std::uint32_t p, std::uint32_t tsUs, std::uint64_t ts) {
  hal::CanFrame f = makeFrame(messageDef(Msg::FswConfig, kFswNode), 0);
  putUnsigned(f, config_fields::kPulsesPerRev, p);
  putUnsigned(f, config_fields::kSamplePeriodUs, tsUs);
  putUnsigned(f, config_fields::kWindow, 18);
  putUnsigned(f, config_fields::kThetaE, 10);
  return formatCandumpLine(f, ts, "vcan0") + "\n";
}

std::string setLines(std::uint32_t index, std::uint32_t count, std::uint64_t ts, int parts = 6) {
  core::TachoTelemetry t{};
  t.sampleIndex = index;
  t.count = count;
  t.periods = 1;
  t.status = core::status::kCountValid;
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  encodeTelemetry(t, NodeCounters{}, static_cast<std::uint8_t>(index), fr);
  std::string s;
  for (int i = 0; i < parts; ++i)
    s += formatCandumpLine(fr[static_cast<std::size_t>(i)], ts + i, "vcan0") + "\n";
  return s;
}
}  // namespace

TEST(CandumpCountLog, TelemetryBecomesTheCountLog) {
  std::string text = configLine(18, 100000, 1000);
  text += "(1.000000) vcan0 101#0000000000000000\n";  // a wheel counter frame: not telemetry
  text += setLines(1, 5, 2000) + setLines(2, 6, 3000) + setLines(3, 5, 4000, 4) + setLines(5, 7, 5000);
  text += "(1.000000) vcan0 202#00\n";  // wrong DLC
  io::CountLog log;
  ASSERT_EQ(countLogFromCandump(text, "bus.log", log), "");
  ASSERT_EQ(log.pulsesPerRev, 18);
  ASSERT_DOUBLE_EQ(*log.tsSec, 0.1);
  ASSERT_EQ(log.size(), 3U);
  EXPECT_DOUBLE_EQ(log.t[0], 0.1);
  EXPECT_DOUBLE_EQ(log.t[2], 0.5);
  EXPECT_EQ(log.count[1], 6);
  EXPECT_EQ(log.metadata["can_telemetry_sets_truncated"], "1");
  EXPECT_EQ(log.metadata["can_telemetry_sets_lost"], "2");  // 2 -> 5: 3 truncated, 4 never sent
  EXPECT_EQ(log.metadata["can_wrong_dlc"], "1");
  EXPECT_EQ(log.metadata["source"], "candump");
}

TEST(CandumpCountLog, WithoutConfigTheLogCannotSayPAndTs) {
  io::CountLog log;
  const std::string err = countLogFromCandump(setLines(1, 5, 0), "bus.log", log);
  EXPECT_NE(err.find("FSW_CONFIG"), std::string::npos) << err;
}

TEST(CandumpCountLog, AConfigurationChangeIsNamedWithItsLine) {
  io::CountLog log;
  const std::string text = configLine(18, 100000, 0) + setLines(1, 5, 10) + configLine(36, 100000, 20);
  const std::string err = countLogFromCandump(text, "bus.log", log);
  EXPECT_NE(err.find("bus.log:8:"), std::string::npos) << err;
  EXPECT_NE(err.find("P 18 -> 36"), std::string::npos) << err;
}

TEST(CandumpCountLog, AMalformedLineIsNamed) {
  io::CountLog log;
  const std::string err = countLogFromCandump(configLine(18, 100000, 0) + "(1.0) vcan0 12#00\n", "bus.log", log);
  EXPECT_NE(err.find("bus.log:2:"), std::string::npos) << err;
}

TEST(CandumpCountLog, NoTelemetryIsAClearError) {
  io::CountLog log;
  const std::string err = countLogFromCandump("(1.000000) vcan0 123#00\n", "bus.log", log);
  EXPECT_NE(err.find("no complete flight-node telemetry"), std::string::npos) << err;
}

// A recorder killed or out of disk while writing leaves its last line cut: whatever byte the
// recording stops at, the log reads up to its last complete line (the samples a prefix of the
// whole log's), the cut line is counted, and no line is reported as malformed.
TEST(CandumpCountLog, ARecordingCutAtAnyByteReadsUpToItsLastCompleteLine) {
  std::string text = configLine(18, 100000, 1000);
  for (std::uint32_t i = 1; i <= 3; ++i) {
    text += setLines(i, 4 + i, 1000 + 100 * i);
  }
  io::CountLog whole;
  ASSERT_EQ(countLogFromCandump(text, "bus.log", whole), "");
  ASSERT_EQ(whole.size(), 3U);
  EXPECT_EQ(whole.metadata["can_cut_last_line"], "0");
  std::size_t cutRead = 0;
  for (std::size_t k = 1; k < text.size(); ++k) {
    const std::string part = text.substr(0, k);
    io::CountLog log;
    const std::string err = countLogFromCandump(part, "bus.log", log);
    if (!err.empty()) {
      // too little left for a sample: a whole-log problem, never a line of it
      EXPECT_EQ(err.rfind("bus.log: ", 0), 0U) << "cut at byte " << k << ": " << err;
      continue;
    }
    ASSERT_LE(log.size(), whole.size());
    for (std::size_t i = 0; i < log.size(); ++i) {
      EXPECT_EQ(log.count[i], whole.count[i]) << "cut at byte " << k;
      EXPECT_DOUBLE_EQ(log.t[i], whole.t[i]) << "cut at byte " << k;
    }
    const bool midLine = part.back() != '\n';
    CandumpRecord r;
    const bool lastParses = parseCandumpLine(part.substr(part.rfind('\n') + 1), r).empty();
    EXPECT_EQ(log.metadata["can_cut_last_line"], midLine && !lastParses ? "1" : "0") << "cut at byte " << k;
    cutRead += midLine && !lastParses ? 1U : 0U;
  }
  EXPECT_GT(cutRead, 100U);  // most cut points read (a whole set complete before them)
}
