#include "rwtacho/io/edge_counter.hpp"

#include <algorithm>
#include <cmath>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

bool parseEdgePolarity(const std::string& text, EdgePolarity& out) {
  if (text == "rising") {
    out = EdgePolarity::Rising;
  } else if (text == "falling") {
    out = EdgePolarity::Falling;
  } else if (text == "both") {
    out = EdgePolarity::Both;
  } else {
    return false;
  }
  return true;
}

const char* edgePolarityName(EdgePolarity p) {
  switch (p) {
    case EdgePolarity::Rising: return "rising";
    case EdgePolarity::Falling: return "falling";
    case EdgePolarity::Both: return "both";
  }
  return "?";
}

std::string countEdges(const LogicTrace& trace, const EdgeCountOptions& opt, CountLog& out) {
  out = CountLog{};
  if (!(opt.tsSec > 0.0) || !std::isfinite(opt.tsSec)) {
    return "the sampling period Ts must be > 0 seconds (give --ts S)";
  }
  if (!(opt.boundaryPhaseSec >= 0.0) || !std::isfinite(opt.boundaryPhaseSec)) {
    return "the boundary phase must be >= 0 seconds";
  }
  if (!(trace.tickSec > 0.0)) {
    return "the capture has no time base";
  }
  std::vector<std::int64_t> edges;
  if (opt.polarity != EdgePolarity::Falling) {
    edges.insert(edges.end(), trace.rising.begin(), trace.rising.end());
  }
  if (opt.polarity != EdgePolarity::Rising) {
    edges.insert(edges.end(), trace.falling.begin(), trace.falling.end());
  }
  std::sort(edges.begin(), edges.end());
  const double spanSec = static_cast<double>(trace.endTick - trace.startTick) * trace.tickSec;
  if (edges.empty()) {
    const std::string level = trace.initialLevel < 0 ? "unknown" : std::to_string(trace.initialLevel);
    return "channel " + trace.channel + " has no " +
           (opt.polarity == EdgePolarity::Both ? std::string("") : std::string(edgePolarityName(opt.polarity)) + " ") +
           "edges in the " + formatReal(spanSec) + " s capture (level " + level +
           (trace.rising.empty() && trace.falling.empty() ? ", never changes" : "") + "): wrong channel?";
  }
  // Ts and the phase in ticks; exact integers when they are whole ticks (the usual case)
  const double tsTicks = opt.tsSec / trace.tickSec;
  const double phaseTicks = opt.boundaryPhaseSec / trace.tickSec;
  const bool whole = std::fabs(tsTicks - std::round(tsTicks)) <= 1e-9 * tsTicks &&
                     std::fabs(phaseTicks - std::round(phaseTicks)) <= 1e-9 * std::max(1.0, phaseTicks) &&
                     std::round(tsTicks) >= 1.0;
  const auto span = static_cast<double>(trace.endTick - trace.startTick);
  const auto samples = static_cast<std::int64_t>(std::floor((span - phaseTicks) / tsTicks + 1e-9));
  if (samples < 1) {
    return "the capture is " + formatReal(spanSec) + " s long, shorter than one sample (phase " +
           formatReal(opt.boundaryPhaseSec) + " s + Ts " + formatReal(opt.tsSec) + " s)";
  }
  const auto tsWhole = static_cast<std::int64_t>(std::llround(tsTicks));
  const auto phaseWhole = static_cast<std::int64_t>(std::llround(phaseTicks));
  // boundary n in ticks (as a double when not whole ticks: an edge tick e is inside when e <= b)
  auto boundary = [&](std::int64_t n) {
    return whole ? static_cast<double>(trace.startTick + phaseWhole + n * tsWhole)
                 : static_cast<double>(trace.startTick) + phaseTicks + static_cast<double>(n) * tsTicks;
  };
  out.tsSec = opt.tsSec;
  out.t.reserve(static_cast<std::size_t>(samples));
  out.count.reserve(static_cast<std::size_t>(samples));
  std::size_t e = 0;
  const double b0 = boundary(0);
  while (e < edges.size() && static_cast<double>(edges[e]) <= b0) {
    ++e;  // before the first boundary: not in any sample
  }
  std::size_t counted = 0;
  for (std::int64_t n = 1; n <= samples; ++n) {
    const double b = boundary(n);
    std::int64_t c = 0;
    while (e < edges.size() && static_cast<double>(edges[e]) <= b) {
      ++c;
      ++e;
    }
    counted += static_cast<std::size_t>(c);
    out.t.push_back(b * trace.tickSec);
    out.count.push_back(c);
  }
  if (counted == 0) {
    return "channel " + trace.channel + " has no " + std::string(edgePolarityName(opt.polarity)) +
           " edges inside the sampled span (they all lie before the first boundary): wrong boundary phase?";
  }
  out.metadata["capture"] = trace.description;
  out.metadata["capture_channel"] = trace.channel;
  out.metadata["capture_edges"] = edgePolarityName(opt.polarity);
  out.metadata["boundary_phase_s"] = formatReal(opt.boundaryPhaseSec);
  out.metadata["ts"] = formatReal(opt.tsSec);
  return "";
}

}  // namespace rwtacho::io
