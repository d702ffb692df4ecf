// candump -L log -> count log (can/candump_count_log.hpp).
#include "rwtacho/can/candump_count_log.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/sample_boundaries.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"
#include "rwtacho/core/telemetry.hpp"
#include "rwtacho/io/line_reader.hpp"

namespace rwtacho::can {

namespace {

std::string decodeCandump(io::LineReader& in, const std::string& name, BoundaryMode mode, io::CountLog& out) {
  out = io::CountLog{};
  TelemetryAssembler tel;
  std::uint64_t lines = 0, fdFrames = 0, foreign = 0, badDlc = 0, errorFrames = 0, configFrames = 0;
  std::uint64_t notValid = 0, multiPeriod = 0, stale = 0, cutLastLine = 0;
  std::uint32_t p = 0, tsUs = 0;
  bool haveConfig = false, haveSample = false;
  std::uint32_t lastIndex = 0;
  std::uint64_t sampleNo = 0;  // sample_index unwrapped (it wraps at 2^32): times keep increasing
  std::uint64_t setNo = 0;     // the same for every set (rows or not)
  std::uint32_t lastRxDropped = 0, lastBad = 0, lastWheelLost = 0;
  std::vector<double> avgRpm, status, bandLo, bandHi, nodeFlags, estRpm, estUnc, missing, spurious, faultIndex;
  std::vector<double> offsetUs, wheelFrames, nodeCount;  // TEL_TIMING (version 3); NaN: not known
  std::vector<SetBoundary> sets;                         // every completed set, in log order: where its boundary was
  std::uint64_t lineNo = 0;
  std::string line;
  std::string readErr;
  while (nextRecordingLine(in, name, line, lineNo, readErr)) {
    const bool unterminated = !in.lineEnded();
    if (line.empty()) {
      continue;
    }
    ++lines;
    CandumpRecord r;
    const std::string err = parseCandumpLine(line, r);
    if (!err.empty()) {
      if (unterminated) {
        // the recording stopped in the middle of its last line (a recorder killed or out of disk
        // while writing it): every complete line before it is data, the cut one is counted
        ++cutLastLine;
        --lines;
        continue;
      }
      return name + ":" + std::to_string(lineNo) + ": " + err;
    }
    if (r.fd) {
      ++fdFrames;
      continue;
    }
    const MessageDef* def = nullptr;
    const FrameCheck c = checkFrame(r.frame, def);
    if (c == FrameCheck::ErrorFrame) {
      ++errorFrames;
      continue;
    }
    if (c == FrameCheck::WrongDlc) {
      ++badDlc;
      continue;
    }
    if (c != FrameCheck::Ok) {
      ++foreign;  // other traffic on the bus (commands of other nodes, other protocols)
      continue;
    }
    if (def->msg == Msg::FswConfig) {
      const auto pp = static_cast<std::uint32_t>(getUnsigned(r.frame, config_fields::kPulsesPerRev));
      const auto ts = static_cast<std::uint32_t>(getUnsigned(r.frame, config_fields::kSamplePeriodUs));
      if (pp == 0U || ts == 0U) {
        return name + ":" + std::to_string(lineNo) + ": FSW_CONFIG with pulses_per_rev or sample_period 0";
      }
      if (pp > 1024U) {  // the count-log contract's range (src/io/count_log.cpp)
        return name + ":" + std::to_string(lineNo) + ": FSW_CONFIG with pulses_per_rev " + std::to_string(pp) +
               ": a count log takes 1..1024";
      }
      if (haveConfig && (pp != p || ts != tsUs)) {
        return name + ":" + std::to_string(lineNo) + ": the flight node's configuration changes here (P " +
               std::to_string(p) + " -> " + std::to_string(pp) + ", Ts " + std::to_string(tsUs) + " -> " +
               std::to_string(ts) + " us): split the log at this line";
      }
      p = pp;
      tsUs = ts;
      haveConfig = true;
      ++configFrames;
      continue;
    }
    TelemetrySet s;
    if (!tel.feed(r.frame, *def, s)) {
      continue;
    }
    lastRxDropped = s.node.rxDropped;
    lastBad = s.node.badFrames;
    lastWheelLost = s.node.wheelFramesLost;
    // the boundary as it happened (version-3 sets that say it is known); a version-4 set's
    // TEL_EDGES describes the tick of an earlier set
    SetBoundary b;
    b.rawIndex = s.tel.sampleIndex;
    setNo = sets.empty() ? s.tel.sampleIndex
                         : setNo + static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                       static_cast<std::int32_t>(s.tel.sampleIndex - sets.back().rawIndex)));
    b.index = setNo;
    b.count = static_cast<std::int64_t>(s.tel.count);
    b.timed = s.version >= 3U && (s.node.nodeFlags & node_flag::kBoundaryTimed) != 0U;
    b.offsetUs = static_cast<double>(s.node.boundaryOffsetUs);
    b.edgeUs = s.node.boundaryEdgeUs;
    b.seq = s.seq;
    if (s.version >= 4U && s.node.edgesAge >= 1U) {
      // TEL_EDGES: the tick of the set `age` sets earlier (by sequence number) on the wheel's clock
      const auto target = static_cast<std::uint8_t>(s.seq - s.node.edgesAge);
      for (std::size_t back = 1U; back <= tel_edges::kMaxAge && back <= sets.size(); ++back) {
        SetBoundary& then = sets[sets.size() - back];
        if (then.seq == target) {
          then.hasInstant = true;
          then.instantUs = s.node.tickInstantUs;
          then.step = s.node.tickStep;
          then.beforeUs = s.node.edgeBeforeUs;
          then.afterUs = s.node.edgeAfterUs;
          break;
        }
      }
    }
    sets.push_back(b);
    if ((s.tel.status & core::status::kCountValid) == 0U) {
      ++notValid;
      continue;
    }
    if (s.tel.periods != 1U) {
      ++multiPeriod;  // spans several periods (task overrun): not a count per Ts
      continue;
    }
    if (haveSample && static_cast<std::int32_t>(s.tel.sampleIndex - lastIndex) <= 0) {
      ++stale;  // a repeated or older sample (duplicate or reordered set)
      continue;
    }
    sampleNo = haveSample ? sampleNo + static_cast<std::uint32_t>(s.tel.sampleIndex - lastIndex) : s.tel.sampleIndex;
    haveSample = true;
    lastIndex = s.tel.sampleIndex;
    sets.back().isRow = true;
    sets.back().index = sampleNo;
    avgRpm.push_back(static_cast<double>(s.tel.avgSpeedRpmQ16) / 65536.0);
    status.push_back(static_cast<double>(s.tel.status));
    bandLo.push_back(static_cast<double>(s.tel.bandLo));
    bandHi.push_back(static_cast<double>(s.tel.bandHi));
    nodeFlags.push_back(static_cast<double>(s.node.nodeFlags));
    // the estimator and pulse health (version-2 sets; 0 in a version-1 log)
    estRpm.push_back(static_cast<double>(s.tel.estSpeedRpmQ16) / 65536.0);
    estUnc.push_back(static_cast<double>(s.tel.estUncertaintyQ16) / 65536.0);
    missing.push_back(static_cast<double>(s.tel.missingPulses));
    spurious.push_back(static_cast<double>(s.tel.spuriousEdges));
    faultIndex.push_back(s.tel.pulseFaultKind == 0U ? -1.0 : static_cast<double>(s.tel.pulseFaultIndex));
    offsetUs.push_back(sets.back().timed ? sets.back().offsetUs : std::nan(""));
    wheelFrames.push_back(s.version >= 3U ? static_cast<double>(s.node.wheelFrames) : std::nan(""));
    nodeCount.push_back(static_cast<double>(s.tel.count));
  }
  if (!readErr.empty()) {
    return readErr;  // a line beyond the reader's bound, a read error
  }
  if (lines == 0U) {
    return name + ": empty candump log";
  }
  if (nodeCount.empty()) {
    return name + ": no complete flight-node telemetry set (TEL_SAMPLE..TEL_EDGES, ids 0x202..0x2B2) in " +
           std::to_string(lines) + " frames";
  }
  if (!haveConfig) {
    return name + ": no FSW_CONFIG frame (id 0x292): the log does not say P and Ts";
  }
  out.pulsesPerRev = static_cast<int>(p);
  out.tsSec = static_cast<double>(tsUs) * 1e-6;
  // t and count: where each sample's boundaries were (can/sample_boundaries.hpp); t_nominal
  // keeps the tick's instant, node_count the node's own count
  const PlacedSamples placed = placeSamples(sets, *out.tsSec, mode);
  std::vector<double> nominal;
  for (const SetBoundary& b : sets) {
    if (b.isRow) {
      nominal.push_back(static_cast<double>(b.index) * *out.tsSec);
    }
  }
  out.t = placed.t;
  out.count = placed.count;
  auto prune = [&](auto& v) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (placed.keep[i] != 0) {
        v[k++] = v[i];
      }
    }
    v.resize(k);
  };
  prune(out.t);
  prune(out.count);
  for (auto* v : {&avgRpm, &status, &bandLo, &bandHi, &nodeFlags, &estRpm, &estUnc, &missing, &spurious, &faultIndex,
                  &nominal, &offsetUs, &wheelFrames, &nodeCount}) {
    prune(*v);
  }
  if (out.t.empty()) {
    return placed.grid ? name + ": no telemetry set whose count is exact at its tick on the wheel's clock (" +
                             std::to_string(placed.offGrid) +
                             " not: the edges next to the latched totals not known; decode with the boundaries "
                             "as received instead)"
                       : name + ": no telemetry set whose sample spans one period (" +
                             std::to_string(placed.offPeriod) + " with boundaries too far from their ticks)";
  }
  out.metadata["pulses_per_rev"] = std::to_string(p);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", *out.tsSec);
  out.metadata["ts"] = buf;
  out.extraColumns = {
      "avg_rpm",         "status",         "band_lo",        "band_hi",           "node_flags", "est_rpm",
      "est_uncertainty", "missing_pulses", "spurious_edges", "pulse_fault_index", "t_nominal",  "boundary_offset_us",
      "wheel_frames",    "node_count"};
  out.extra = {avgRpm,  status,   bandLo,     bandHi,  nodeFlags, estRpm,      estUnc,
               missing, spurious, faultIndex, nominal, offsetUs,  wheelFrames, nodeCount};
  auto meta = [&](const char* k, std::uint64_t v) { out.metadata[k] = std::to_string(v); };
  out.metadata["source"] = "candump";
  out.metadata["can_boundaries"] = placed.grid ? "grid" : "received";
  meta("can_frames", lines);
  meta("can_telemetry_sets", tel.complete());
  meta("can_telemetry_sets_lost", tel.sets().lost());
  meta("can_telemetry_sets_truncated", tel.truncated());
  meta("can_telemetry_duplicate_frames", tel.duplicateFrames());
  meta("can_telemetry_sets_reordered", tel.sets().reordered());
  meta("can_samples_not_valid", notValid);
  meta("can_samples_multi_period", multiPeriod);
  meta("can_samples_stale", stale);
  meta("can_wrong_dlc", badDlc);
  meta("can_error_frames", errorFrames);
  meta("can_fd_frames", fdFrames);
  meta("can_other_frames", foreign);
  meta("can_config_frames", configFrames);
  meta("can_cut_last_line", cutLastLine);
  if (placed.grid) {
    meta("can_boundaries_exact", placed.boundariesExact);
    meta("can_boundaries_off_line", placed.boundariesMoved);
    meta("can_samples_off_grid", placed.offGrid);
    meta("can_counts_corrected", placed.countsCorrected);
    std::snprintf(buf, sizeof buf, "%.1f", placed.clockOffsetUs);
    out.metadata["can_wheel_clock_offset_us"] = buf;
    std::snprintf(buf, sizeof buf, "%.2f", placed.clockRatePpm);
    out.metadata["can_wheel_clock_rate_ppm"] = buf;
  } else {
    meta("can_boundaries_timed", placed.boundariesTimed);
    meta("can_samples_off_period", placed.offPeriod);
  }
  meta("fsw_rx_dropped", lastRxDropped);
  meta("fsw_bad_frames", lastBad);
  meta("fsw_wheel_frames_lost", lastWheelLost);
  return "";
}

}  // namespace

std::string countLogFromCandump(const std::string& text, const std::string& name, io::CountLog& out,
                                BoundaryMode mode) {
  io::LineReader in(text);
  return decodeCandump(in, name, mode, out);
}

std::string readCountLogAnyFormat(const std::string& path, io::CountLog& out, BoundaryMode mode) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return io::readCountLog(path, out);  // its own "cannot open" message
  }
  char head[256];
  in.read(head, sizeof head);
  const std::string first(head, static_cast<std::size_t>(in.gcount()));
  if (!looksLikeCandump(first.substr(0, first.find('\n') == std::string::npos ? first.size() : first.find('\n')))) {
    return io::readCountLog(path, out);
  }
  in.close();
  // streamed: the decoder holds its samples, not the recording
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return io::readCountLog(path, out);
  }
  io::LineReader lines(f);
  const std::string err = decodeCandump(lines, path, mode, out);
  std::fclose(f);
  return err;
}

}  // namespace rwtacho::can
