// A recorded bus log decoded into the count-log contract; losses counted, bad input named.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>
#include <string>

#include "bus_bench.hpp"
#include "rwtacho/can/candump_count_log.hpp"
#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"
#include "rwtacho/can/wheel_count_log.hpp"
#include "rwtacho/io/count_log.hpp"

using namespace rwtacho;
using namespace rwtacho::can;
using rwtacho::can::test::BusBench;

namespace {
std::string configLine(std::uint32_t p, std::uint32_t tsUs, std::uint64_t ts) {
  hal::CanFrame f = makeFrame(messageDef(Msg::FswConfig, kFswNode), 0);
  putUnsigned(f, config_fields::kPulsesPerRev, p);
  putUnsigned(f, config_fields::kSamplePeriodUs, tsUs);
  putUnsigned(f, config_fields::kWindow, 18);
  putUnsigned(f, config_fields::kThetaE, 10);
  return formatCandumpLine(f, ts, "vcan0") + "\n";
}

std::string setLines(std::uint32_t index, std::uint32_t count, std::uint64_t ts,
                     int parts = static_cast<int>(kTelemetryFrames), const NodeCounters& node = NodeCounters{},
                     std::uint8_t version = kProtocolVersion) {
  core::TachoTelemetry t{};
  t.sampleIndex = index;
  t.count = count;
  t.periods = 1;
  t.status = core::status::kCountValid;
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  encodeTelemetry(t, node, static_cast<std::uint8_t>(index), fr);
  putUnsigned(fr[1], tel_speed::kVersion, version);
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

TEST(CandumpCountLog, TheEstimatorAndPulseHealthBecomeColumns) {
  core::TachoTelemetry t{};
  t.sampleIndex = 3;
  t.count = 9;
  t.periods = 1;
  t.status = core::status::kCountValid | core::status::kCaptureEstimate | core::status::kPulseMissing;
  t.estSpeedRpmQ16 = (30 << 16) + 32768;  // 30.5 rpm
  t.estUncertaintyQ16 = 16384;            // 0.25 pulses
  t.missingPulses = 4;
  t.spuriousEdges = 1;
  t.pulseFaultIndex = 11;
  t.pulseFaultKind = 1;
  std::array<hal::CanFrame, kTelemetryFrames> fr{};
  encodeTelemetry(t, NodeCounters{}, 3, fr);
  std::string text = configLine(18, 100000, 0);
  for (const auto& f : fr)
    text += formatCandumpLine(f, 10, "vcan0") + "\n";
  io::CountLog log;
  ASSERT_EQ(countLogFromCandump(text, "bus.log", log), "");
  ASSERT_EQ(log.size(), 1U);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < log.extraColumns.size(); ++i)
      if (log.extraColumns[i] == name)
        return log.extra[i][0];
    ADD_FAILURE() << "no column " << name;
    return -99.0;
  };
  EXPECT_DOUBLE_EQ(column("est_rpm"), 30.5);
  EXPECT_DOUBLE_EQ(column("est_uncertainty"), 0.25);
  EXPECT_DOUBLE_EQ(column("missing_pulses"), 4.0);
  EXPECT_DOUBLE_EQ(column("spurious_edges"), 1.0);
  EXPECT_DOUBLE_EQ(column("pulse_fault_index"), 11.0);
}

// Protocol version 3: TEL_TIMING says where the latched total was read against the tick's nominal
// instant; that is the sample boundary the counts refer to, so it is t (t_nominal keeps the tick).
// A set that does not know it (flag clear) and a version-2 set keep the nominal instant.
TEST(CandumpCountLog, TheBoundaryAsItHappenedIsTheSampleTime) {
  NodeCounters early{}, late{}, unknown{};
  early.nodeFlags = node_flag::kBoundaryTimed;
  early.boundaryOffsetUs = -1500;
  late.nodeFlags = node_flag::kBoundaryTimed;
  late.boundaryOffsetUs = 2000;
  unknown.boundaryOffsetUs = 3000;  // not flagged as known: ignored
  const int all = static_cast<int>(kTelemetryFrames);
  const std::string text = configLine(18, 100000, 0) + setLines(1, 5, 10, all, early) + setLines(2, 6, 20, all, late) +
                           setLines(3, 5, 30, all, unknown) +
                           setLines(4, 6, 40, static_cast<int>(kTelemetryFramesV2), late, 2U);
  io::CountLog log;
  ASSERT_EQ(countLogFromCandump(text, "bus.log", log), "");
  ASSERT_EQ(log.size(), 4U);
  EXPECT_DOUBLE_EQ(log.t[0], 0.1 - 0.0015);
  EXPECT_DOUBLE_EQ(log.t[1], 0.2 + 0.002);
  EXPECT_DOUBLE_EQ(log.t[2], 0.3);
  EXPECT_DOUBLE_EQ(log.t[3], 0.4) << "a version-2 set has no TEL_TIMING";
  std::size_t nominal = 0, offset = 0;
  for (std::size_t i = 0; i < log.extraColumns.size(); ++i) {
    nominal = log.extraColumns[i] == "t_nominal" ? i : nominal;
    offset = log.extraColumns[i] == "boundary_offset_us" ? i : offset;
  }
  ASSERT_NE(nominal, 0U);
  EXPECT_DOUBLE_EQ(log.extra[nominal][1], 0.2);
  EXPECT_DOUBLE_EQ(log.extra[offset][1], 2000.0);
  EXPECT_TRUE(std::isnan(log.extra[offset][2]));
  EXPECT_EQ(log.metadata["can_boundaries_timed"], "2");
}

// A count whose boundaries a stall moved to less than Ts/2 or more than 3 Ts/2 apart is not a count
// per Ts (as a count spanning several periods is not): left out and counted, never mis-timed.
TEST(CandumpCountLog, ACountThatDoesNotSpanAboutOnePeriodIsLeftOut) {
  NodeCounters on{}, late{}, early{};
  on.nodeFlags = late.nodeFlags = early.nodeFlags = node_flag::kBoundaryTimed;
  late.boundaryOffsetUs = 60000;
  early.boundaryOffsetUs = -50000;
  const int all = static_cast<int>(kTelemetryFrames);
  io::CountLog log;
  // spans: sample 2 0.16 s (too long), sample 3 -0.01 s (too short), sample 4 0.15 s (kept: the bound)
  ASSERT_EQ(countLogFromCandump(configLine(18, 100000, 0) + setLines(1, 5, 10, all, on) +
                                    setLines(2, 6, 20, all, late) + setLines(3, 6, 30, all, early) +
                                    setLines(4, 6, 40, all, on) + setLines(5, 6, 50, all, on),
                                "bus.log", log),
            "");
  ASSERT_EQ(log.size(), 3U);
  EXPECT_DOUBLE_EQ(log.t[0], 0.1);
  EXPECT_DOUBLE_EQ(log.t[1], 0.4);
  EXPECT_DOUBLE_EQ(log.t[2], 0.5);
  EXPECT_EQ(log.metadata["can_samples_off_period"], "2");
}

// The recordings are read through io::LineReader: a line beyond its 1 MiB bound (a binary file,
// not a recording) is named with its line, not slurped.
TEST(CandumpCountLog, ALineBeyondTheReadersBoundIsNamed) {
  io::CountLog log;
  const std::string text = configLine(18, 100000, 0) + "(1.000000) vcan0 202#" + std::string(1U << 20, 'A') + "\n";
  const std::string err = countLogFromCandump(text, "bus.log", log);
  EXPECT_NE(err.find("bus.log:2: line longer than 1048576 bytes"), std::string::npos) << err.substr(0, 200);
  const std::string werr = countLogFromWheelFrames(text, "bus.log", WheelLogOptions{0.005, 18}, log);
  EXPECT_NE(werr.find("bus.log:2: line longer than 1048576 bytes"), std::string::npos) << werr.substr(0, 200);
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
  // the line after the config line and one telemetry set
  EXPECT_NE(err.find("bus.log:" + std::to_string(kTelemetryFrames + 2U) + ":"), std::string::npos) << err;
  EXPECT_NE(err.find("P 18 -> 36"), std::string::npos) << err;
}

TEST(CandumpCountLog, AMalformedLineIsNamed) {
  io::CountLog log;
  const std::string err = countLogFromCandump(configLine(18, 100000, 0) + "(1.0) vcan0 12#00\n", "bus.log", log);
  EXPECT_NE(err.find("bus.log:2:"), std::string::npos) << err;
}

// Defect 20 (fuzz_candump, corpus regress_pulses_per_rev_beyond_the_count_log): an FSW_CONFIG
// with pulses_per_rev 35 328 decoded into a count log that the count-log reader refuses
// (1..1024). Such a recording is refused by name, with its line; 1024 still decodes and reads back.
TEST(CandumpCountLog, PulsesPerRevBeyondTheCountLogIsRefusedWithItsLine) {
  io::CountLog log;
  std::string err = countLogFromCandump(configLine(35328, 100000, 0) + setLines(1, 5, 10), "bus.log", log);
  EXPECT_NE(err.find("bus.log:1: FSW_CONFIG with pulses_per_rev 35328"), std::string::npos) << err;
  err = countLogFromCandump(setLines(1, 5, 10) + configLine(1025, 100000, 20) + setLines(2, 5, 30), "bus.log", log);
  // the line after the frames of one telemetry set
  EXPECT_NE(err.find("bus.log:" + std::to_string(kTelemetryFrames + 1U) + ": FSW_CONFIG with pulses_per_rev 1025"),
            std::string::npos)
      << err;
  ASSERT_EQ(countLogFromCandump(configLine(1024, 100000, 0) + setLines(1, 5, 10) + setLines(2, 6, 20), "bus.log", log),
            "");
  EXPECT_EQ(log.pulsesPerRev, 1024);
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(io::writeCountLog(f, log, "bus.csv"), "");
  std::rewind(f);
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) {
    text.append(buf, n);
  }
  std::fclose(f);
  io::CountLog back;
  ASSERT_EQ(io::parseCountLog(text, "bus.csv", back), "");
  EXPECT_EQ(back.pulsesPerRev, 1024);
  EXPECT_EQ(back.count, log.count);
}

// fuzz_candump (session 17): sample_index wraps at 2^32 (its signal says so); a set whose index
// wrapped forward is the next sample, and its time must keep increasing, not fall back to 0.
TEST(CandumpCountLog, ASampleIndexThatWrapsKeepsTimeIncreasing) {
  io::CountLog log;
  const std::string text =
      configLine(18, 100000, 0) + setLines(0xFFFFFFFFU, 5, 10) + setLines(0U, 6, 20) + setLines(1U, 7, 30);
  ASSERT_EQ(countLogFromCandump(text, "bus.log", log), "");
  ASSERT_EQ(log.size(), 3U);
  EXPECT_LT(log.t[0], log.t[1]);
  EXPECT_LT(log.t[1], log.t[2]);
  EXPECT_NEAR(log.t[1] - log.t[0], 0.1, 1e-6);  // t is about 4.3e8 s here: a double holds it to 6e-8 s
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

// VM test 14's bus at 611 rpm (tests/can/bus_bench.hpp: an edge timeline of its own, a node whose
// clock estimate wanders, so 10-25 boundaries a log fall off the decoder's line, as in CI's log of
// 15) with one set lost on the bus (a gap). Every decoded count must be exactly the pulses between
// the decoded sample's boundaries as a reader of the count log takes them: from the previous row's
// t where the log is contiguous (a step of at most 1.5 Ts), else from t - Ts; t on the wheel's
// clock through the line the decoder reports (can_wheel_clock_offset_us at the first row's
// start, can_wheel_clock_rate_ppm). Within 1.5 us of an edge the line's rounding decides: such a
// row is counted apart, not checked.
TEST(CandumpCountLog, EveryDecodedCountIsThePulsesBetweenItsBoundariesAsAReaderTakesThem) {
  std::size_t rows = 0, wrong = 0, moved = 0, ambiguous = 0;
  for (std::uint32_t run = 1; run <= 6U; ++run) {
    BusBench b;
    b.seed = run;
    b.firstEdgeUs = 517.0 * run;
    const std::string text = b.log(1800, 900);
    io::CountLog log;
    ASSERT_EQ(countLogFromCandump(text, "bus_611.log", log), "");
    ASSERT_EQ(log.metadata["can_boundaries"], "grid");
    const double offsetUs = std::stod(log.metadata["can_wheel_clock_offset_us"]);
    const double ratePpm = std::stod(log.metadata["can_wheel_clock_rate_ppm"]);
    moved += std::stoul(log.metadata["can_boundaries_off_line"]);
    // the first instant the line was fitted through: the first set's tick (all of them known)
    const double x0 = 1.0 * BusBench::kTsUs;
    auto wheelAt = [&](double tSec) {
      const double tick = tSec * 1e6;
      // the line is modulo 2^24 us: unwrapped near the bench's own clock there
      const double near = static_cast<double>(b.wheelMinusNode) + tick;
      double w = tick + offsetUs + ratePpm * 1e-6 * (tick - x0);
      w += std::round((near - w) / 16777216.0) * 16777216.0;
      return w;
    };
    for (std::size_t i = 0; i < log.size(); ++i) {
      const bool contiguous = i > 0 && log.t[i] - log.t[i - 1] <= 1.5 * 0.02;
      const double from = contiguous ? log.t[i - 1] : log.t[i] - 0.02;
      const double w0 = wheelAt(from), w1 = wheelAt(log.t[i]);
      const std::int64_t truth = b.beforeReal(w1) - b.beforeReal(w0);
      if (b.beforeReal(w1 - 1.5) != b.beforeReal(w1 + 1.5) || b.beforeReal(w0 - 1.5) != b.beforeReal(w0 + 1.5)) {
        ++ambiguous;
        continue;
      }
      ++rows;
      if (log.count[i] != truth) {
        ++wrong;
        ADD_FAILURE() << "run " << run << ", row " << i << " t " << log.t[i] << ": count " << log.count[i]
                      << ", pulses between its boundaries " << truth;
      }
    }
  }
  EXPECT_EQ(wrong, 0U);
  EXPECT_GE(rows, 6U * 1760U);
  EXPECT_GE(moved, 30U) << "the bench: boundaries off the line";
  EXPECT_LE(ambiguous, 30U) << "the bench: about 1 boundary in 900 within 1.5 us of an edge";
}
