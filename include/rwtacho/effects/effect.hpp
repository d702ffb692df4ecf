// A physical effect: one unit with a name, documented parameters with units, a forward model
// (how it changes the simulated wheel, tacho, clock or counter) and, in its ModelTerm, a fit
// (how the analysis estimates its parameters from counts). The simulator and the analysis use
// the same unit, so the model and the data always mean the same thing by a name.
//
// Adding an effect = one file under src/effects/ + one line in src/effects/registry.cpp
// (docs/tutorial-analysis-loop.md walks through it).
//
// Simulation hooks, in pipeline order (each has a no-op default):
//   geometry     simGeometry:     pulse offsets (deg) of the P pulses
//   trajectory   simTrajectory:   speed profile and angle terms of the wheel
//   sample clock simSampleTimes:  true instants of the OBC's samples
//   edges        makeEdgeStage:   a streaming stage on the time-ordered edge stream
//   counter      simCounts:       what the OBC's counter reports per sample
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/effects/params.hpp"
#include "rwtacho/effects/rng.hpp"
#include "rwtacho/effects/trajectory.hpp"

namespace rwtacho::effects {

/// What one simulation run is (the CLI's flags).
struct SimSetup {
  int pulsesPerRev = 18;
  double tsSec = 0.1;
  double rpm = 0.0;       ///< initial / constant speed, rpm (negative: reverse rotation)
  double phaseDeg = 0.0;  ///< wheel angle at t = 0
  std::uint64_t seed = 1;
  std::size_t samples = 0;
  double durationSec() const { return tsSec * static_cast<double>(samples); }
};

/// One tacho edge on the line: its time and which pulse made it (-1: not a real pulse).
struct Edge {
  double tSec;
  std::int32_t pulse;
};

class EdgeSink {
 public:
  virtual ~EdgeSink() = default;
  virtual void accept(const Edge& e) = 0;
  /// No edge earlier than tSec will follow.
  virtual void flushUntil(double tSec) = 0;
};

/// A streaming stage on the edge stream. Receives edges in non-decreasing time and must emit
/// them to `next` in non-decreasing time. A stage that can move an edge earlier than it arrives
/// declares by how much (lookaheadSec), so the simulator generates far enough ahead.
class EdgeStage : public EdgeSink {
 public:
  explicit EdgeStage(EdgeSink* next) : next_(next) {}
  virtual double lookaheadSec() const { return 0.0; }
  void flushUntil(double tSec) override { next_->flushUntil(tSec - lookaheadSec()); }

 protected:
  EdgeSink* next_;
};

class ModelTerm;  // the analysis side, rwtacho/effects/model_term.hpp

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  /// One line: what physical effect this is.
  virtual std::string summary() const = 0;
  /// One line: what it looks like in a count log (the analysis quotes it as evidence).
  virtual std::string signature() const = 0;
  virtual std::vector<ParamSpec> params() const = 0;
  /// Extra checks beyond the ParamSpec ranges for a simulation (e.g. required keys).
  /// Returns "" when fine.
  virtual std::string checkForSimulation(const Params& p, const SimSetup& setup) const;

  virtual void simGeometry(const Params&, const SimSetup&, Rng&, std::vector<double>& /*offsetsDeg*/) const {}
  virtual std::string simTrajectory(const Params&, const SimSetup&, Trajectory&) const { return ""; }
  virtual void simSampleTimes(const Params&, const SimSetup&, Rng&,
                              std::vector<double>& /*tSec, index 0 = start*/) const {}
  virtual std::unique_ptr<EdgeStage> makeEdgeStage(const Params&, const SimSetup&, Rng*, EdgeSink* /*next*/) const {
    return nullptr;
  }
  /// True for effects that act on the edge stream (they rule out the O(log P) fast path).
  virtual bool actsOnEdges() const { return false; }
  /// Order of edge stages: physical order on the line (jitter, then spurious, then missed
  /// at the receiver, then the debounce filter). Lower first.
  virtual int edgeStageOrder() const { return 0; }
  virtual void simCounts(const Params&, const SimSetup&, std::vector<std::int64_t>& /*counts*/) const {}
  /// Width of the counter the OBC reads, bits (32 unless this effect narrows it).
  virtual unsigned counterBits(const Params&) const { return 32U; }
  /// True when a run takes at most one instance of this effect: its parameters describe the
  /// whole wheel or counter (the pulse geometry, the counter's width), so a second instance would
  /// contradict the first. The simulator refuses a second instance.
  virtual bool singleInstance() const { return false; }
  /// The true parameters of a simulated run, for "true beside fitted" (rwtacho simulate
  /// --record-truth), under the keys the analysis side's fitted() reports. `offsetsDeg` are the
  /// pulse offsets the run drew (simGeometry). Default: the numeric parameters as given.
  virtual std::vector<std::pair<std::string, double>> trueParams(const Params& p,
                                                                 const std::vector<double>& offsetsDeg) const;

  /// The analysis side of this effect (nullptr: the analysis does not know how to fit it).
  virtual std::unique_ptr<ModelTerm> makeTerm() const;
};

}  // namespace rwtacho::effects
