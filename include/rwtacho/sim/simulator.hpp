// The wheel simulator: an exact tacho edge generator with the effects library applied.
//
// Pipeline (effects/effect.hpp): geometry -> trajectory -> sample clock -> edges -> counter.
// Two ways to count, giving the same counts (tests/sim checks it count for count):
//   fast path   constant speed and no edge effect: each sample's count is C(A_n) - C(A_(n-1))
//               on the exact nanodegree grid (model/forward.hpp), O(log P) per sample whatever the
//               speed;
//   edge path   every edge time is found by inverting the trajectory (closed form, or a safeguarded
//               Newton iteration to effects::kTimeTolSec), streamed through the edge effects in
//               time order and binned into the sample intervals (tau_(n-1), tau_n].
//
// The sample angles A_n (sampleAngleNdeg) decide every tie: a pulse at angle a belongs to sample
// n when A_(n-1) < a <= A_n (forward) or A_n <= a < A_(n-1) (reverse: the mirror image, so that
// in time both read "crossed in (tau_(n-1), tau_n]", the count-log contract). The edge path
// computes each raw edge time and then clamps it into the interval its integer angle selects, so
// the two paths agree exactly, including the paper's boundary ties (600 rpm, Tables 2-12).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/effects/effect.hpp"
#include "rwtacho/model/forward.hpp"

namespace rwtacho::sim {

struct EffectInstance {
  const effects::Effect* effect;
  effects::Params params;
};

struct SimRequest {
  effects::SimSetup setup;
  std::vector<EffectInstance> effects;
  bool forceEdgePath = false;
  /// Called now and then on long runs with the fraction done (0..1).
  std::function<void(double)> progress;
};

/// The true sampling instants and the static parts of a run, shared by both counting paths.
struct RunPlan {
  model::PulseGeometry geometry;
  std::vector<double> offsetsDeg;       ///< offset of each pulse k (the P values used)
  std::vector<double> sampleTimes;      ///< true instants tau_0 .. tau_N, seconds (tau_0 = start)
  std::vector<double> sampleDeviation;  ///< tau_n - n*Ts, seconds (exact-grid fast path)
  std::unique_ptr<effects::Trajectory> trajectory;
  bool fastPath = false;
  unsigned counterBits = 32U;
  /// Constant-speed grid of the sample angles (valid for any trajectory that isConstantSpeed()):
  /// A_n = startNdeg + n*stepNdeg + llround(degPerSec * sampleDeviation[n] * 1e9).
  model::AngleNdeg startNdeg = 0;
  model::AngleNdeg stepNdeg = 0;
  double degPerSec = 0.0;
};

/// A_n: the wheel angle at the true sampling instant tau_n on the nanodegree grid, n = 0..N. On
/// the constant-speed grid (the fast path's) when the trajectory is constant, else the rounded
/// trajectory angle at tau_n. Both counting paths use this one definition.
model::AngleNdeg sampleAngleNdeg(const RunPlan& plan, std::size_t n);

/// Largest |wheel angle| a run may reach, degrees: nanodegrees must fit in 64 bits (9.2e9 deg).
inline constexpr double kMaxAbsAngleDeg = 9.0e9;

/// Validates the request and prepares a run. Returns "" or an error naming the problem.
std::string plan(const SimRequest& req, RunPlan& out);

/// Receives final edges (after every edge effect) in time order, and the sample boundaries
/// interleaved with them: onTick(n) fires when time passes tau_n (n = 0..N). Edges of the
/// warm-up before tau_0 are shown too (before onTick(0)); edges after tau_N are not.
class EdgeObserver {
 public:
  virtual ~EdgeObserver() = default;
  virtual void onEdge(const effects::Edge& e) = 0;
  virtual void onTick(std::size_t n, double tauSec) = 0;
};

struct SimResult {
  std::vector<double> tNominal;      ///< n*Ts, n = 1..N
  std::vector<std::int64_t> counts;  ///< what the OBC logs for sample n (after counter effects)
  std::vector<double> refRpm;        ///< true speed at the true instant tau_n
  std::vector<double> offsetsDeg;
  bool fastPath = false;
  std::uint64_t edges = 0;  ///< final edges inside the run, (tau_0, tau_N] (edge path)
  /// Calls of PulseGeometry::cumulative (an O(log P) binary search). The fast path makes exactly
  /// N + 1 of them whatever the speed; the edge path makes none (it walks the pulses).
  std::uint64_t geometryLookups = 0;
};

/// Runs the whole simulation. `observer` (optional) sees every edge and tick in time order and
/// forces the edge path. Returns "" or an error.
std::string simulate(const SimRequest& req, SimResult& out, EdgeObserver* observer = nullptr);

/// Streams the final edges of a planned run in time order, for the HAL edge sources
/// (simulated time and real time, sim/sim_hal.hpp). Edge::pulse is the pulse number k (the
/// k-th of the P nominal positions, before misplacement), -1 for a spurious edge.
class EdgeStream {
 public:
  EdgeStream(const SimRequest& req, const RunPlan& plan);
  ~EdgeStream();
  EdgeStream(const EdgeStream&) = delete;
  EdgeStream& operator=(const EdgeStream&) = delete;
  /// Emits every final edge with t <= tSec, in order, to `fn`.
  void emitUntil(double tSec, const std::function<void(const effects::Edge&)>& fn);
  std::uint64_t emitted() const { return emitted_; }

 private:
  class Terminal;
  void generateRawUntil(double tSec);
  void advanceBin();

  const RunPlan& plan_;
  std::vector<std::unique_ptr<effects::EdgeStage>> stages_;
  std::vector<effects::Rng> rngs_;
  std::unique_ptr<Terminal> terminal_;
  effects::EdgeSink* head_ = nullptr;
  double lookahead_ = 0.0;
  // the next raw pulse: sorted position index within its revolution, and that revolution's base
  std::size_t nextIndex_ = 0;
  model::AngleNdeg revBaseNdeg_ = 0;
  std::vector<std::int32_t> pulseOfSorted_;  // sorted position index -> pulse number k
  int direction_ = 0;
  double generatedUntil_ = -1e300;
  double lastRawT_ = -1e300;
  std::uint64_t emitted_ = 0;
  bool constantSpeed_ = false;
  model::AngleNdeg startNdeg_ = 0;
  double secPerNdeg_ = 0.0;
  // bin cursor: the first sample n (0..N, N+1 past the end) whose angle A_n reaches the pulse
  std::size_t bin_ = 0;
  model::AngleNdeg binAngle_ = 0;  // A_bin (valid while bin_ <= N)
};

}  // namespace rwtacho::sim
