// Real interrupt preemption of the ISR -> task hand-off on the emulated Cortex-M4 (issue 12): a
// fast timer interrupt (stress_isr.cpp) calls the core's edge and tick ISR entries while this
// loop reads the latch's snapshot, the counter's capture pair and total, and steps the task, for
// RWTACHO_STRESS_INTERRUPTS interrupts. Every value the core hands the task is checked against the
// interrupt's own tally (tally.hpp):
//   torn:     a snapshot reported consistent whose count is not the tally's for its tick, or a
//             capture pair whose capture is not 7 x its total;
//   lost/dup: a step whose count differs from the tally's edges between its two ticks, a total
//             that went backwards, or a final total that differs from the tally's edges.
// Prints one STRESS line on the board's console (tests/firmware/check_stress.py reads it); main's
// status is 0 when nothing was torn, lost or duplicated. Boards: the MPS2-AN386 (Cortex-M4F,
// AtomicSync) and the micro:bit (Cortex-M0, CriticalSectionSync under PRIMASK): stress_board.hpp.
#include <cstdint>
#include <initializer_list>

#include "channel.hpp"
#include "stress_board.hpp"
#include "tally.hpp"
#include "text_line.hpp"

namespace {

using rwtacho::demo::TextLine;
namespace stress = rwtacho::stress;

constexpr std::uint32_t kInterrupts = RWTACHO_STRESS_INTERRUPTS;
/// Loop bound: an iteration (eight rounds of reads and a step, about 1 500 instructions) sees
/// several interrupts (they come every 100..260 instructions), so the interrupt count ends it.
constexpr std::uint32_t kMaxIterations = kInterrupts;
constexpr std::uint32_t kReadsPerStep = 8U;

struct Findings {
  std::uint32_t reads = 0U;
  std::uint32_t steps = 0U;
  std::uint32_t tornAccepted = 0U;      // consistent snapshot with a foreign count
  std::uint32_t retriesExhausted = 0U;  // snapshot reported inconsistent (allowed: flagged, not used)
  std::uint32_t tooOld = 0U;            // tick no longer in the ring: not checkable
  std::uint32_t countMismatch = 0U;     // step count != tally's edges between the ticks
  std::uint32_t captureTorn = 0U;
  std::uint32_t captureRetries = 0U;
  std::uint32_t backwards = 0U;
};

std::uint32_t popcount(const volatile std::uint32_t* bits) {
  std::uint32_t n = 0U;
  for (std::uint32_t w = 0U; w < stress::kPcWords; ++w) {
    const std::uint32_t v = bits[w];
    for (std::uint32_t b = 0U; b < 32U; ++b) {
      n += (v >> b) & 1U;
    }
  }
  return n;
}

bool inRing(std::uint32_t tick, const stress::Tally& t) { return t.ticks - tick < stress::kRing - 1U; }

}  // namespace

int main() {
  stress::boardStart();
  stress::Tally& t = stress::tally();
  rwtacho::core::TachoConfig cfg = rwtacho::core::defaultConfig();
  cfg.maxRpm = rwtacho::core::cfg::kMaxRpm;  // the stress counts 8 edges per tick whatever the period
  if (stress::task().configure(cfg) != rwtacho::core::ConfigError::Ok) {
    return 3;
  }
  stress::startStress();

  Findings f;
  std::uint32_t lastSeq = 0U;
  std::uint32_t lastTotal = 0U;
  for (std::uint32_t i = 0U; i < kMaxIterations && t.interrupts < kInterrupts; ++i) {
    // kReadsPerStep rounds of the read paths (short: most interrupts would land in the step
    // otherwise), then one step on the newest consistent tick
    rwtacho::core::TickSample s{0U, 0U, false};
    for (std::uint32_t r = 0U; r < kReadsPerStep; ++r) {
      t.inRead = 1U;
      const rwtacho::core::TickSample snap = stress::latch().read();
      const rwtacho::core::PairRead c = stress::counter().lastCapture();
      const std::uint32_t total = stress::counter().total();
      t.inRead = 0U;
      ++f.reads;
      if (!snap.consistent) {
        ++f.retriesExhausted;
      } else if (snap.tickSeq != 0U) {
        if (!inRing(snap.tickSeq, t)) {
          ++f.tooOld;
        } else if (snap.counterRaw != t.tickTotal[snap.tickSeq % stress::kRing]) {
          ++f.tornAccepted;
        }
        s = snap;
      }
      if (!c.ok) {
        ++f.captureRetries;
      } else if (c.value.b != c.value.a * stress::kCaptureStep) {
        ++f.captureTorn;
      }
      if (total - lastTotal >= 0x8000'0000U) {
        ++f.backwards;
      }
      lastTotal = total;
    }
    if (s.consistent && s.tickSeq != lastSeq) {
      t.inStep = 1U;
      const rwtacho::core::TachoTelemetry& tel = stress::task().step(s);
      t.inStep = 0U;
      if (lastSeq != 0U && inRing(lastSeq, t) && inRing(s.tickSeq, t) &&
          tel.count != t.tickTotal[s.tickSeq % stress::kRing] - t.tickTotal[lastSeq % stress::kRing]) {
        ++f.countMismatch;
      }
      lastSeq = s.tickSeq;
      ++f.steps;
    }
  }
  stress::stopStress();
  const std::uint32_t finalTotal = stress::counter().total();

  // one text line, written in two parts (each within TextLine's capacity)
  TextLine what;
  what.text("STRESS ").field("interrupts", t.interrupts).field("edges", t.edges).field("ticks", t.ticks);
  what.field("reads", f.reads).field("steps", f.steps).field("reads_preempted", t.readsPreempted);
  what.field("steps_preempted", t.stepsPreempted).field("read_pcs", popcount(t.readPcs));
  what.field("step_pcs", popcount(t.stepPcs)).field("pc_outside", t.pcOutside);
  TextLine found;
  found.field("torn_accepted", f.tornAccepted).field("retries_exhausted", f.retriesExhausted);
  found.field("too_old", f.tooOld).field("count_mismatch", f.countMismatch).field("capture_torn", f.captureTorn);
  found.field("capture_retries", f.captureRetries).field("backwards", f.backwards);
  found.field("final_total", finalTotal).field("lost_or_duplicated", finalTotal - t.edges).text("\n");
  for (const TextLine* part : {&what, &found}) {
    if (part->truncated() || !stress::print(part->data(), part->size())) {
      return 6;
    }
  }
  const bool clean = f.tornAccepted == 0U && f.countMismatch == 0U && f.captureTorn == 0U && f.backwards == 0U &&
                     finalTotal == t.edges;
  return clean ? 0 : 1;
}
