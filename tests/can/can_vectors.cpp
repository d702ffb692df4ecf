// can_vectors: frames made by the project's encoders, with the values they should decode to,
// for an independent decoder (check_dbc.py: canmatrix reading the DBC, python-can reading the
// log). Writes LOG (candump -L) and EXPECTED (one line per frame: id, then name=value pairs in
// physical units, computed from the inputs, not from the decoder).
//   1. every signal of every message, with raw values spread over its whole range (extremes
//      included), put with the table-driven encoder;
//   2. telemetry sets from core::TachoTelemetry through encodeTelemetry, the values taken
//      from the struct fields (so a wrong field mapping fails too).
#include <cinttypes>
#include <cstdio>
#include <cstdlib>

#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"

using namespace rwtacho;

namespace {
std::uint64_t lcg(std::uint64_t& s) {
  s = s * 6364136223846793005ULL + 1442695040888963407ULL;
  return s >> 11U;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: can_vectors LOG EXPECTED\n");
    return 2;
  }
  std::FILE* log = std::fopen(argv[1], "w");
  std::FILE* exp = std::fopen(argv[2], "w");
  if (log == nullptr || exp == nullptr) {
    std::fprintf(stderr, "can_vectors: cannot write %s or %s\n", argv[1], argv[2]);
    return 1;
  }
  std::uint64_t rng = 12345U;
  std::uint64_t ts = 1700000000000000ULL;
  for (const can::MessageDef& m : can::kMessages) {
    for (int round = 0; round < 6; ++round) {
      hal::CanFrame f = can::makeFrame(m, 0U);
      std::fprintf(exp, "%" PRIu32, f.id);
      for (const can::SignalDef* sig : m.signals) {
        const can::SignalDef& s = *sig;
        const double factor = std::strtod(s.factor, nullptr);
        if (s.isSigned) {
          const std::int64_t max = static_cast<std::int64_t>((1ULL << (s.bits - 1U)) - 1U);
          std::int64_t v = round == 0   ? -max - 1
                           : round == 1 ? max
                           : round == 2 ? -1
                           : round == 3 ? 0
                                        : static_cast<std::int64_t>(lcg(rng) % (2ULL * max)) - max;
          can::putSigned(f, s, v);
          std::fprintf(exp, " %s=%.17g", s.name, static_cast<double>(v) * factor);
        } else {
          const std::uint64_t max = (1ULL << s.bits) - 1U;
          std::uint64_t v = round == 0 ? 0U : round == 1 ? max : round == 2 ? 1U : lcg(rng) % (max + 1U);
          can::putUnsigned(f, s, v);
          std::fprintf(exp, " %s=%.17g", s.name, static_cast<double>(v) * factor);
        }
      }
      std::fprintf(exp, "\n");
      std::fprintf(log, "%s\n", can::formatCandumpLine(f, ts += 1000U, "vcan0").c_str());
    }
  }
  for (int k = 0; k < 3; ++k) {
    core::TachoTelemetry t{};
    t.sampleIndex = 4000000000U + static_cast<std::uint32_t>(k);
    t.count = 279612U - static_cast<std::uint32_t>(k);
    t.periods = 1U;
    t.windowFill = 18U;
    t.avgSpeedRpmQ16 = k == 1 ? -(6000 << 16) - 12345 : (6000 << 16) + 32768;
    t.bandLo = 279000U;
    t.bandHi = 279700U;
    t.status = 0x0000'7FFFU >> k;
    t.overrunTicks = 7U;
    t.violationsLow = 65535U;
    t.violationsHigh = 3U;
    t.consecutiveViolations = 2U;
    t.maxConsecutiveViolations = 200U;
    t.estSpeedRpmQ16 = k == 2 ? -(33 << 16) - 21845 : (5999 << 16) + 1;
    t.estUncertaintyQ16 = 98304U + static_cast<std::uint64_t>(k);
    t.missingPulses = 65535U - static_cast<std::uint32_t>(k);
    t.spuriousEdges = 12U;
    t.droppedEdges = 255U;
    t.pulseFaultIndex = static_cast<std::uint16_t>(1023 - k);
    t.pulseFaultKind = static_cast<std::uint8_t>(k + 1);
    t.estimatorKind = static_cast<std::uint8_t>(k);
    const can::NodeCounters n{1234U,
                              56U,
                              78U,
                              9U,
                              10U,
                              0x03FFU,
                              k == 1 ? -8388608 : 123456 - k,
                              0xFFFFFFU - static_cast<std::uint32_t>(k),
                              17U,
                              0xABCDEFU - static_cast<std::uint32_t>(k),
                              k == 2 ? -128 : 3 - k,
                              15U - static_cast<std::uint32_t>(k),
                              1023U - static_cast<std::uint32_t>(k),
                              1U + static_cast<std::uint32_t>(k)};
    std::array<hal::CanFrame, can::kTelemetryFrames> fr{};
    can::encodeTelemetry(t, n, static_cast<std::uint8_t>(250 + k), fr);
    const unsigned seq = 250U + static_cast<unsigned>(k);
    std::fprintf(exp, "%" PRIu32 " seq=%u sample_index=%" PRIu32 " count=%" PRIu32 "\n", fr[0].id, seq, t.sampleIndex,
                 t.count);
    std::fprintf(exp, "%" PRIu32 " seq=%u avg_speed=%.17g periods=%u window_fill=%u version=4\n", fr[1].id, seq,
                 t.avgSpeedRpmQ16 / 65536.0, t.periods, t.windowFill);
    std::fprintf(exp, "%" PRIu32 " seq=%u band_lo=%" PRIu32 " band_hi=%" PRIu32 " consecutive_violations=%u\n",
                 fr[2].id, seq, t.bandLo, t.bandHi, t.consecutiveViolations);
    std::fprintf(exp, "%" PRIu32 " seq=%u status=%" PRIu32 " node_flags=%u max_consecutive_violations=%u\n", fr[3].id,
                 seq, t.status, n.nodeFlags, t.maxConsecutiveViolations);
    std::fprintf(exp,
                 "%" PRIu32 " seq=%u overrun_ticks=%" PRIu32 " rx_dropped=%" PRIu32 " bad_frames=%" PRIu32
                 " wheel_frames_lost=%" PRIu32 "\n",
                 fr[4].id, seq, t.overrunTicks, n.rxDropped, n.badFrames, n.wheelFramesLost);
    std::fprintf(exp,
                 "%" PRIu32 " seq=%u violations_low=%" PRIu32 " violations_high=%" PRIu32 " tx_dropped=%" PRIu32
                 " wheel_frames_disordered=%" PRIu32 "\n",
                 fr[5].id, seq, t.violationsLow, t.violationsHigh, n.txDropped, n.wheelFramesDisordered);
    std::fprintf(exp, "%" PRIu32 " seq=%u est_speed=%.17g est_uncertainty=%.17g\n", fr[6].id, seq,
                 t.estSpeedRpmQ16 / 65536.0, static_cast<double>(t.estUncertaintyQ16) / 65536.0);
    std::fprintf(exp,
                 "%" PRIu32 " seq=%u missing_pulses=%" PRIu32 " spurious_edges=%" PRIu32 " dropped_edges=%" PRIu32
                 " pulse_fault_index=%u pulse_fault_kind=%u estimator=%u\n",
                 fr[7].id, seq, t.missingPulses, t.spuriousEdges, t.droppedEdges, t.pulseFaultIndex, t.pulseFaultKind,
                 t.estimatorKind);
    std::fprintf(
        exp, "%" PRIu32 " seq=%u boundary_offset=%" PRId32 " boundary_edge_time=%" PRIu32 " wheel_frames=%" PRIu32 "\n",
        fr[8].id, seq, n.boundaryOffsetUs, n.boundaryEdgeUs, n.wheelFrames);
    std::fprintf(exp,
                 "%" PRIu32 " seq=%u tick_instant=%" PRIu32 " tick_step=%" PRId32 " age=%" PRIu32
                 " edge_before=%" PRIu32 " edge_after=%" PRIu32 "\n",
                 fr[9].id, seq, n.tickInstantUs, n.tickStep, n.edgesAge, n.edgeBeforeUs, n.edgeAfterUs);
    for (const hal::CanFrame& f : fr) {
      std::fprintf(log, "%s\n", can::formatCandumpLine(f, ts += 1000U, "vcan0").c_str());
    }
  }
  return (std::fclose(log) == 0 && std::fclose(exp) == 0) ? 0 : 1;
}
