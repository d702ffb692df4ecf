// The engine's internal state and the functions its parts share (private to src/analysis).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "pulse_slips.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::analysis {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int kBaseHalfWidth = 3;                         // states either side of the predicted pulse index
constexpr double kStructureEmissionFloor = 1e-3;          // see refitStructure()
constexpr std::size_t kProgressiveBlock = 256;            // samples of the first block of progressiveStart()
constexpr std::int64_t kTransitionCacheCounts = 1 << 16;  // logged counts with a cached transition row
constexpr double kGapFactor = 1.5;                        // a time step above 1.5 Ts is a gap (lost samples)
constexpr double kSharpBoundary = 1e-9;                   // pulse spacings: a boundary spread below this is sharp
// fitAll() and structureLoop(): a refit that gains less than this (nats per sample) has converged
constexpr double kGainPerSample = 1e-6;

struct Engine::Impl {
  // ---- data layout ----
  std::size_t nSamples = 0;
  std::size_t nBoundaries = 0;
  std::vector<std::size_t> sampleEnd;   // boundary index at the end of sample n
  std::vector<char> isReset;            // boundary starts a segment (no count leads into it)
  std::vector<double> tB;               // nominal time of each boundary
  std::vector<double> refBase;          // integrated |ref_rpm| in pulse spacings (0 without ref)
  std::vector<double> nominalSpeed;     // |ref_rpm| in spacings/s, or the mean count rate
  std::vector<std::int64_t> countsEff;  // counts after the counter model (unwrapped)
  int P = 0;
  double ts = 0.0;
  bool hasRef = false;

  // ---- model ----
  effects::ModelSlots slots;
  std::vector<double> theta;  // linear trajectory parameters
  int nAffine = 0;            // 0, 1 (phase) or 2 (phase, speed)
  double tCentre = 0.0;
  double tScale = 1.0;
  double uShift = 0.0;             // fixes the gauge between pulse offsets and phase
  std::vector<std::int64_t> path;  // most likely A_b
  bool havePath = false;
  bool haveTheta = false;
  bool startEvaluable = false;  // referenceStart() left theta describing its trajectory

  // ---- the edge filter's accepted pulses (acceptEdges()) ----
  std::vector<std::int64_t> accepted;        // pulse indices j of accepted edges, increasing
  std::vector<std::int64_t> acceptedBefore;  // per boundary: number of accepted edges <= u_b, minus 1
  std::int64_t acceptedBase = 0;             // j index of the first candidate pulse

  // ---- slip pmf cache: one row of 2H+1 values per true count (a single row without channels) ----
  int deltaHalf = kBaseHalfWidth;  // H: the slip tables cover delta = -H..H
  int stateHalf = kBaseHalfWidth;  // W <= H: the forward/Viterbi window holds 2W+1 states
  std::vector<double> transFlat;   // per logged count c: the 2H+1 transition probabilities
  std::vector<char> transFilled;
  bool fullSlipWindow = false;  // EngineOptions::fullSlipWindow
  std::vector<double> pmfFlat;
  std::vector<char> pmfFilled;
  std::vector<double> pmfMean;
  PulseSlips pulseSlips;  // the tables of channels that depend on which pulses pass (pulse_slips.hpp)

  // scoreTrajectory() inside a scan (progressiveStart()): the likelihoods of the sharp-emission
  // trajectories already scored, by what the forward pass reads of them (phaseKey()), and the
  // early stop of a pass that cannot beat the scan's best (-inf: none)
  std::map<std::vector<std::int64_t>, double>* scoreMemo = nullptr;
  double scoreAbandonBelow = -std::numeric_limits<double>::infinity();
  // scoreTrajectory(): the edge filter gives only the counts per boundary (acceptedBefore), not
  // the accepted pulses (accepted, left empty), which only the structure fit's brackets read
  bool edgeCountsOnly = false;

  // Viterbi storage
  std::vector<std::int64_t> winLo;
  std::vector<std::uint16_t> back;  // per boundary * maxWin
  int maxWin = 0;
};

/// The terms' contributions into the model's slots.
void rebuildSlots(const std::vector<std::unique_ptr<effects::ModelTerm>>& terms, effects::ModelSlots& slots,
                  bool hasRef, int pulsesPerRev);

/// Pulse j at j + d_(j mod P): the engine's offsets (effects::PulseGeometry).
using Geometry = effects::PulseGeometry;

// Column layout of the linear trajectory: [phase][speed] then every basis.
struct Design {
  int nAffine = 0;
  std::vector<int> basisOffset;
  int nCols = 0;
  int maxNnz = 0;
};

// ---- the trajectory (trajectory.cpp)
Design layout(const Engine::Impl& m);
/// Evaluates the sparse design row of boundary b.
int designRow(const Engine::Impl& m, const Design& d, const effects::BasisContext& ctx, std::size_t b, int* idx,
              double* val, double* fixedPart = nullptr);
void computeSpeed(const Engine::Impl& m, const std::vector<double>& u, std::vector<double>& speed);
/// The terms hold their own trajectory coefficients; theta holds the free ones side by side.
/// Pull: the terms' current values into theta (missing ones 0).
void pullCoefficients(Engine::Impl& m, const Design& d);
/// Push: theta's values back to their terms.
void pushCoefficients(Engine::Impl& m, const Design& d);
/// Builds u from theta (and the reference). The basis context sees the previous u as its base.
void computeTrajectory(Engine::Impl& m, const Design& d, std::vector<double>& u, std::vector<double>& speed);
/// Everything that follows from a trajectory u: its speed, the pulses the edge filter accepts, the
/// counts unwrapped against it.
void deriveFromTrajectory(Engine::Impl& m, const Observations& obs, const Geometry& g, const std::vector<double>& u,
                          std::vector<double>& speed);

// ---- the edge filter (accepted_edges.cpp): which pulses the model's edge filter (ModelSlots::edgeFilter,
// e.g. a debounce) accepts along the trajectory; none without a filter
void acceptEdges(Engine::Impl& m, const Geometry& g, const std::vector<double>& u);

// ---- the counter (counter_unwrap.cpp): the logged counts unwrapped against the trajectory by the
// model's counter (ModelSlots::counter); the logged counts as they are without one
void unwrapCounts(Engine::Impl& m, const Observations& obs, const Geometry& g, const std::vector<double>& u,
                  bool haveTrajectory);

// ---- the slip tables (slip_tables.cpp)
/// The slip pmf of `truePulses` pulses, pmf[delta + H] for delta = -H..H, cached by count.
const double* slipPmf(Engine::Impl& m, std::int64_t truePulses, double slipFloor);
/// Sizes the slip tables and the window of states for the current channels; clears the caches.
void prepareSlips(Engine::Impl& m);
/// The mean slip of a sample with c true pulses (the floored table's).
double expectedDelta(Engine::Impl& m, std::int64_t c, double slipFloor);
/// The slip channels' own expected |delta| for a sample with c true pulses (no floor): the
/// exposure against which the report tests where the slips on the most likely path fall.
double expectedAbsSlip(const Engine::Impl& m, std::int64_t c);
/// The transition probabilities of one sample with logged count c: trans[delta + H] =
/// P(delta | c + delta true pulses) for delta = -H..H (0 where c + delta < 0). Cached by count
/// (they depend on nothing else), so the forward and Viterbi inner loops read a table.
const double* transitions(Engine::Impl& m, std::int64_t c, bool uniform, const double* t0, double slipFloor,
                          std::vector<double>& scratch);

// ---- the forward pass and Viterbi (forward_pass.cpp)
struct Emission;
struct ForwardOut {
  double logLik = 0.0;
  std::vector<double>* nll = nullptr;      // per sample
  std::vector<double>* entropy = nullptr;  // per sample predictive entropy
  // A scan that keeps only the best of several passes (referenceStart()) stops a pass as soon as
  // it cannot end above this: logLik is then -inf. Exact: each sample adds at most the log of its
  // transition row's sum plus that of its largest emission (the previous states sum to 1).
  double abandonBelow = kNegInf;
};

/// The forward algorithm over A_b, windowed: the states lo..lo+2H around the most likely
/// previous state advanced by the logged count (and the channels' expected slip).
void runForward(Engine::Impl& m, const Emission& em, double slipFloor, ForwardOut& out);
/// Viterbi (max-product in the linear domain, renormalised by the maximum at each boundary),
/// with the back pointers kept per boundary and a backtrack per segment: sets m.path.
void runViterbi(Engine::Impl& m, const Emission& em, double slipFloor);

// ---- the initial fits (initial_fits.cpp)
/// The cumulative observed counts as the path, each segment's start at its expected pulse index.
void initialPath(Engine::Impl& m);
/// How many reference phase scans (Engine::referenceStart()) ran their second half of passes on
/// another fit thread than the first, since the program started (for tests).
std::size_t referenceScanHalvesElsewhere();
/// progressiveStart()'s ranking of its spectral speeds on the first samples: the scores it ran and
/// those that stopped early, since the program started (for tests).
std::size_t progressiveRankScores();
std::size_t progressiveRankScoresStopped();
/// Of those scores, the ones the bound from their first samples did not rule out (each then scored
/// on the whole short block, or read from the memo), since the program started (for tests).
std::size_t progressiveRankFullScores();
/// Whether that ranking may stop a score early (default on; off: every score in full, for the
/// tests that check the early stop changes nothing).
void setProgressiveRankEarlyStop(bool on);
/// Candidate counts per sample of a constant-speed wheel from the spectrum of the first n counts
/// (progressiveStart()'s speeds; each is scored by the likelihood).
std::vector<double> spectralCandidates(const std::vector<std::int64_t>& counts, std::size_t n);
/// The same for a log with gaps: sample i sits at `slot[i]` of the sampling grid (increasing), the
/// slots no sample fills (lost samples) held at the mean, so the sawtooth keeps its phase across a
/// gap. At most the first 2^14 slots are used; `slot[i] = i` is spectralCandidates(counts, n).
std::vector<double> spectralCandidates(const std::vector<std::int64_t>& counts, const std::vector<std::size_t>& slot,
                                       std::size_t n);
/// The sampling-grid slot of each sample: one per sample, a gap (a step above kGapFactor Ts) as
/// many slots as Ts periods it spans.
std::vector<std::size_t> gridSlots(const std::vector<double>& t, double ts);

}  // namespace rwtacho::analysis
