// WHEEL_COUNTER frames -> count log in the wheel's clock (can/wheel_count_log.hpp).
#include "rwtacho/can/wheel_count_log.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/sequence.hpp"
#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {
namespace {

struct EdgeMark {
  std::uint64_t edges;  ///< cumulative count since the first frame
  double timeUs;        ///< wheel clock of that count's last edge, unwrapped
};

/// Edges up to time `b` (inclusive) from the marks; `gap` is set when `b` falls where edges were
/// only known to lie between two marks (they are spread evenly over the gap).
double edgesUpTo(const std::vector<EdgeMark>& m, std::size_t& j, double b, bool& gap) {
  while (j + 1U < m.size() && m[j + 1U].timeUs <= b) {
    ++j;
  }
  gap = false;
  if (j + 1U >= m.size()) {
    return static_cast<double>(m[j].edges);
  }
  const std::uint64_t between = m[j + 1U].edges - m[j].edges - 1U;  // edges before the next mark's last one
  if (between == 0U) {
    return static_cast<double>(m[j].edges);
  }
  gap = true;
  const double span = m[j + 1U].timeUs - m[j].timeUs;
  const double n = static_cast<double>(between + 1U);
  // edge i of the gap (1..between) at m[j].time + span * i / n
  const double upTo = std::floor((b - m[j].timeUs) * n / span);
  return static_cast<double>(m[j].edges) + std::fmin(upTo, static_cast<double>(between));
}

}  // namespace

std::string countLogFromWheelFrames(io::LineReader& in, const std::string& name, const WheelLogOptions& opt,
                                    io::CountLog& out) {
  out = io::CountLog{};
  if (!(opt.tsSec > 0.0)) {
    return name + ": the sampling period must be > 0 s";
  }
  std::vector<EdgeMark> marks, edgeMarks;  // from WHEEL_COUNTER, from WHEEL_EDGES
  SequenceTracker seq, edgeSeq;
  std::uint16_t lastEdgeLow = 0U;
  std::uint32_t lastEdgeTime = 0U;
  std::uint64_t edgeFrames = 0U, edgesMissing = 0U;
  std::uint32_t lastCount = 0U, lastTime = 0U;
  std::uint64_t frames = 0U, wrongDlc = 0U, cutLastLine = 0U, timeWithoutEdge = 0U;
  std::optional<int> configP;
  std::uint64_t lineNo = 0;
  std::string line, readErr;
  while (nextRecordingLine(in, name, line, lineNo, readErr)) {
    const bool unterminated = !in.lineEnded();
    if (line.empty()) {
      continue;
    }
    CandumpRecord r;
    const std::string err = parseCandumpLine(line, r);
    if (!err.empty()) {
      if (unterminated) {
        ++cutLastLine;  // the recording stopped inside its last line
        continue;
      }
      return name + ":" + std::to_string(lineNo) + ": " + err;
    }
    if (r.fd) {
      continue;
    }
    const MessageDef* def = nullptr;
    const FrameCheck c = checkFrame(r.frame, def);
    if (c == FrameCheck::WrongDlc && r.frame.id == frameId(Msg::WheelCounter, kWheelNode)) {
      ++wrongDlc;
      continue;
    }
    if (c != FrameCheck::Ok) {
      continue;
    }
    if (def->msg == Msg::FswConfig) {
      configP = static_cast<int>(getUnsigned(r.frame, config_fields::kPulsesPerRev));
      continue;
    }
    if (def->msg == Msg::WheelEdges) {
      ++edgeFrames;
      if (edgeSeq.accept(r.frame.data[0]) == SeqVerdict::Duplicate) {
        continue;
      }
      const auto first = static_cast<std::uint16_t>(getUnsigned(r.frame, wheel_edges::kFirstEdge));
      const auto time = static_cast<std::uint32_t>(getUnsigned(r.frame, wheel_edges::kEdgeTime));
      const auto next = static_cast<std::uint32_t>(getUnsigned(r.frame, wheel_edges::kNextDelta));
      if (edgeMarks.empty()) {
        edgeMarks.push_back({0U, static_cast<double>(time)});
      } else {
        const auto step = static_cast<std::int16_t>(static_cast<std::uint16_t>(first - lastEdgeLow));
        if (step <= 0) {
          return name + ":" + std::to_string(lineNo) +
                 ": the wheel's edge numbers go back here (the wheel restarted): split the log at this line";
        }
        edgesMissing += static_cast<std::uint64_t>(step - 1);  // edges of lost frames
        edgeMarks.push_back({edgeMarks.back().edges + static_cast<std::uint64_t>(step),
                             edgeMarks.back().timeUs + static_cast<double>((time - lastEdgeTime) & 0xFFFFFFU)});
      }
      lastEdgeLow = first;
      lastEdgeTime = time;
      if (next != 0U) {
        edgeMarks.push_back({edgeMarks.back().edges + 1U, edgeMarks.back().timeUs + static_cast<double>(next - 1U)});
        lastEdgeLow = static_cast<std::uint16_t>(first + 1U);
        lastEdgeTime = (time + next - 1U) & 0xFFFFFFU;
      }
      continue;
    }
    if (def->msg != Msg::WheelCounter) {
      continue;
    }
    ++frames;
    const SeqVerdict v = seq.accept(r.frame.data[0]);
    if (v == SeqVerdict::Duplicate) {
      continue;  // a repeated frame says nothing new (counted in the metadata)
    }
    const auto count = static_cast<std::uint32_t>(getUnsigned(r.frame, wheel_counter::kEdgeCount));
    const auto time = static_cast<std::uint32_t>(getUnsigned(r.frame, wheel_counter::kLastEdgeUs));
    if (marks.empty()) {
      marks.push_back({0U, static_cast<double>(time)});
    } else {
      const auto step = static_cast<std::int32_t>(count - lastCount);  // the counter wraps at 2^32
      if (step < 0) {
        return name + ":" + std::to_string(lineNo) +
               ": the wheel's counter goes back here (the wheel restarted): split the log at this line";
      }
      if (step == 0) {
        continue;  // no new edge (a repeated or duplicated frame)
      }
      const std::uint32_t dt = (time - lastTime) & 0xFFFFFFU;  // last_edge_time wraps at 2^24 us
      if (dt == 0U) {
        ++timeWithoutEdge;  // the count moved but the edge time did not: cannot place it, skip
        lastCount = count;
        continue;
      }
      marks.push_back({marks.back().edges + static_cast<std::uint32_t>(step), marks.back().timeUs + dt});
    }
    lastCount = count;
    lastTime = time;
  }
  if (!readErr.empty()) {
    return readErr;  // a line beyond the reader's bound, a read error
  }
  const std::optional<int> p = opt.pulsesPerRev ? opt.pulsesPerRev : configP;
  if (!p || *p < 1 || *p > 1024) {
    return name + ": pulses per revolution unknown (no FSW_CONFIG frame in the log): give it (1..1024)";
  }
  // the edge events time every edge; the counter frames only the last of each frame's
  const bool fromEdges = edgeMarks.size() >= 2U;
  if (fromEdges) {
    marks.swap(edgeMarks);
  }
  if (marks.size() < 2U) {
    return name + ": fewer than two WHEEL_COUNTER frames with new edges (id 0x101) in " + std::to_string(frames) +
           " counter frames, and fewer than two WHEEL_EDGES edges (id 0x121)";
  }
  const double tsUs = opt.tsSec * 1e6;
  const double t0 = marks.front().timeUs;
  const auto samples = static_cast<std::uint64_t>(std::floor((marks.back().timeUs - t0) / tsUs));
  if (samples == 0U) {
    return name + ": the wheel's frames span less than one sampling period";
  }
  std::size_t j = 0;
  bool gap = false;
  double before = 0.0;
  std::uint64_t interpolated = 0U;
  for (std::uint64_t k = 1U; k <= samples; ++k) {
    const double upTo = edgesUpTo(marks, j, t0 + static_cast<double>(k) * tsUs, gap);
    interpolated += gap ? 1U : 0U;
    out.t.push_back(static_cast<double>(k) * opt.tsSec);
    out.count.push_back(static_cast<std::int64_t>(upTo - before));
    before = upTo;
  }
  out.pulsesPerRev = *p;
  out.tsSec = opt.tsSec;
  out.metadata["pulses_per_rev"] = std::to_string(*p);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", opt.tsSec);
  out.metadata["ts"] = buf;
  auto meta = [&](const char* k, std::uint64_t v) { out.metadata[k] = std::to_string(v); };
  out.metadata["source"] = fromEdges ? "candump-wheel-edges" : "candump-wheel-counter";
  meta("wheel_edge_frames", edgeFrames);
  meta("wheel_edges_of_lost_frames", edgesMissing);
  meta("wheel_frames", frames);
  meta("wheel_frames_lost", seq.lost());
  meta("wheel_frames_disordered", seq.duplicates() + seq.reordered());
  meta("wheel_frames_wrong_dlc", wrongDlc);
  meta("wheel_edges", marks.back().edges);
  meta("wheel_samples_interpolated", interpolated);
  meta("wheel_counts_without_edge_time", timeWithoutEdge);
  meta("can_cut_last_line", cutLastLine);
  return "";
}

std::string countLogFromWheelFrames(const std::string& text, const std::string& name, const WheelLogOptions& opt,
                                    io::CountLog& out) {
  io::LineReader in(text);
  return countLogFromWheelFrames(in, name, opt, out);
}

}  // namespace rwtacho::can
