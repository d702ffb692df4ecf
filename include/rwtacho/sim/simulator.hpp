// The wheel simulator: an exact tacho edge generator with the effects library applied.
//
// Pipeline (effects/effect.hpp): geometry -> trajectory -> sample clock -> edges -> counter.
// Two ways to count, giving the same counts (tests/sim checks it):
//   fast path   constant speed and no edge effect: each sample's count is C(phi_n) - C(phi_(n-1))
//               on the exact nanodegree grid (model/forward.hpp), O(log P) per sample whatever the
//               speed;
//   edge path   every edge time is found by inverting the trajectory (closed form, or a safeguarded
//               Newton iteration to effects::kTimeTolSec), streamed through the edge effects in
//               time order and binned into the sample intervals (t_(n-1), t_n].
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
  std::vector<double> offsetsDeg;      ///< offset of each pulse k (the P values used)
  std::vector<double> sampleTimes;     ///< true instants tau_0 .. tau_N, seconds (tau_0 = start)
  std::vector<double> sampleDeviation; ///< tau_n - n*Ts, seconds (exact-grid fast path)
  std::unique_ptr<effects::Trajectory> trajectory;
  bool fastPath = false;
  unsigned counterBits = 32U;
};

/// Validates the request and prepares a run. Returns "" or an error naming the problem.
std::string plan(const SimRequest& req, RunPlan& out);

/// Receives final edges (after every edge effect) in time order, and the sample boundaries
/// interleaved with them: onTick(n) fires when time passes tau_n (n = 0..N).
class EdgeObserver {
 public:
  virtual ~EdgeObserver() = default;
  virtual void onEdge(const effects::Edge& e) = 0;
  virtual void onTick(std::size_t n, double tauSec) = 0;
};

struct SimResult {
  std::vector<double> tNominal;        ///< n*Ts, n = 1..N
  std::vector<std::int64_t> counts;    ///< what the OBC logs for sample n (after counter effects)
  std::vector<double> refRpm;          ///< true speed at the true instant tau_n
  std::vector<double> offsetsDeg;
  bool fastPath = false;
  std::uint64_t edges = 0;             ///< final edges generated (edge path)
};

/// Runs the whole simulation. `observer` (optional) sees every edge and tick in time order and
/// forces the edge path. Returns "" or an error.
std::string simulate(const SimRequest& req, SimResult& out, EdgeObserver* observer = nullptr);

/// Streams the final edges of a planned run in time order, for the HAL edge sources
/// (simulated time and real time, sim/sim_hal.hpp).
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

  const RunPlan& plan_;
  std::vector<std::unique_ptr<effects::EdgeStage>> stages_;
  std::vector<effects::Rng> rngs_;
  std::unique_ptr<Terminal> terminal_;
  effects::EdgeSink* head_ = nullptr;
  double lookahead_ = 0.0;
  std::int64_t nextPulse_ = 0;
  int direction_ = 0;
  double generatedUntil_ = -1e300;
  std::uint64_t emitted_ = 0;
  bool constantSpeed_ = false;
  double startDeg_ = 0.0;
  double degPerSec_ = 0.0;
};

}  // namespace rwtacho::sim
