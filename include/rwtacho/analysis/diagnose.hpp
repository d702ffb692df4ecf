// The analysis loop: compare the model with a count log, locate where it fails, try each
// candidate effect, name the one that explains the failure, add it, and repeat.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/analysis/spectral_lines.hpp"
#include "rwtacho/analysis/structure_test.hpp"
#include "rwtacho/effects/params.hpp"

namespace rwtacho::analysis {

/// Where the model fails: per-sample error (mean negative log-likelihood) binned five ways.
struct Bin {
  double lo = 0.0;
  double hi = 0.0;
  double meanError = 0.0;  ///< nats per sample in the bin
  double outside = 0.0;    ///< fraction of the bin's samples outside the predicted set
  std::size_t samples = 0;
};
/// One of the samples with the highest error (LOCATE lists them when the error sits in a few).
struct WorstSample {
  std::size_t index = 0;
  double t = 0.0;
  std::int64_t count = 0;  ///< logged
  double predicted = 0.0;  ///< the model's expected count
  double error = 0.0;      ///< -log p(count), nats
};
struct Location {
  std::vector<Bin> byTime;          ///< seconds
  std::vector<Bin> bySpeed;         ///< rpm
  std::vector<Bin> byPulse;         ///< pulse index k at the end of the sample (wheel phase)
  std::vector<Bin> byPhiRem;        ///< phi_rem in degrees, 0 .. 360/P
  std::vector<SpectralLine> lines;  ///< strongest lines of the count residual's spectrum
  /// strongest lines of the wheel angle error's spectrum (the cumulative count residual, trend
  /// removed): a speed oscillation in time shows here at its own frequency
  std::vector<SpectralLine> angleLines;
  std::vector<double> spectrumCyclesPerRev;  ///< for the plot
  std::vector<double> spectrumPower;         ///< for the plot: power / the background (spectral_lines.hpp)
  /// the test of each breakdown against "no structure" (time, speed, wheel phase, phi_rem)
  std::vector<StructureTest> tests;
  /// does the count residual follow one pulse (it is larger where that pulse passes more often)?
  PulseTieTest pulseTie;
  std::vector<WorstSample> worst;  ///< the highest-error samples, worst first
  double worstShare = 0.0;         ///< their share of the whole log's error
  bool concentrated = false;       ///< the error sits in these few samples (worstShare >= 1/2)
  /// pulse k's nominal angle ahead of the wheel's position at the first sample's start boundary,
  /// deg (pulses are numbered from the fitted phase at the log's start: there is no index pulse)
  std::vector<double> pulseAngleDeg;
  std::string summary;  ///< in words
};

/// Speed measured from each count (w_M) against the reference and the paper's bounds.
struct SpeedCheck {
  bool againstReference = false;  ///< ref_rpm, else the fitted trajectory
  double meanErrorRpm = 0.0;
  double rmsErrorRpm = 0.0;
  double maxAbsErrorRpm = 0.0;
  double oneCountRpm = 0.0;      ///< w_M,1CNT (eq 11)
  double misplacementRpm = 0.0;  ///< w_e (eq 31) from the fitted theta_e (0 if none)
  double thetaEDeg = 0.0;
  double withinEq12 = 0.0;  ///< fraction with |w_M - w| <= w_M,1CNT
  double withinEq21 = 0.0;  ///< <= 3 w_M,1CNT
  double withinEq30 = 0.0;  ///< <= w_M,1CNT + w_e
};

struct Candidate {
  std::string effect;
  double error = 0.0;     ///< mean NLL with the effect added
  double deltaBic = 0.0;  ///< BIC(current) - BIC(current + effect): > 0 is better
  int extraDof = 0;
  bool accepted = false;
  bool screened = false;     ///< fitted on the central block only (error on the block, delta BIC scaled)
  bool blockNoise = false;   ///< screened, and its gain on the screen block is no evidence (a likelihood-ratio
                             ///< test, refit_evidence.hpp): not refitted on the whole log, not accepted
  bool identifiable = true;  ///< false: this log cannot show the effect; it was not fitted
  int fitsRun = 0;           ///< fits of the model with it: 1 (warm), 2 (also from scratch, the better kept)
  std::vector<effects::FittedParam> params;
  std::string evidence;
  /// the candidate's own claims (random, constant rate, not tied to the wheel phase) tested
  /// against the log, with the figures; "" when the candidate makes none or was not checked
  std::string claimCheck;
  bool contradicted = false;  ///< a claim failed its test: the candidate is not accepted
  /// its delta BIC against the current model refitted alone (the part of its gain that is its
  /// own, not the refit of the accepted terms); NaN when not computed
  double ownDeltaBic = NAN;
  bool notOwnGain = false;  ///< its own gain is below the acceptance threshold: not accepted
};

struct Step {
  std::vector<std::string> model;  ///< effects in the model before this step
  double errorBefore = 0.0;
  double outsideBefore = 0.0;
  double noiseFloorBefore = 0.0;
  std::vector<Candidate> candidates;  ///< best first
  std::string added;                  ///< "" when none was accepted
  double errorAfter = 0.0;
  double outsideAfter = 0.0;
  double noiseFloorAfter = 0.0;
  std::string note;  ///< ties, identifiability
  /// candidates this log cannot tell apart from the added one (delta BIC within acceptDeltaBic of
  /// it, above the threshold themselves, claims not contradicted): named beside it in the verdict
  std::vector<std::string> aliases;
  std::vector<std::string> aliasText;  ///< the same, each with its figure
};

/// Where a running analysis is (AnalyzeOptions::progress).
struct Progress {
  std::string phase;           ///< "fit the model", "step 1: candidates", "step 1: refit", ...
  std::string candidate;       ///< the candidate just finished, or ""
  std::size_t done = 0;        ///< candidates of this phase finished
  std::size_t total = 0;       ///< candidates of this phase
  double elapsedSec = 0.0;     ///< since the analysis started
  double phaseLeftSec = -1.0;  ///< estimate of the time left in this phase, or < 0 if unknown
};

struct AnalyzeOptions {
  bool diagnose = false;
  int maxSteps = 3;
  double acceptDeltaBic = 10.0;  ///< "very strong" evidence (Kass and Raftery)
  /// Logs over screenAboveSamples screen the candidates on a central block of screenSamples
  /// and refit the most promising on the whole log.
  std::size_t screenSamples = 5'000;
  std::size_t screenAboveSamples = 12'000;
  std::vector<effects::EffectSpec> userEffects;
  unsigned threads = 0;  ///< candidates are fitted in parallel on this many threads; 0: all cores
  bool timing = false;   ///< time each phase and candidate on stderr (the CLI's RWTACHO_TIMING=1)
  /// Called as the analysis goes (serialised: never two calls at once, possibly from a worker
  /// thread): the CLI draws a progress line from it on a terminal. Empty: no progress reports.
  std::function<void(const Progress&)> progress;
};

/// The second diagnosis without ref_rpm (analyze()): when it ran, why, and the other result.
struct RefRerun {
  bool ran = false;
  bool adopted = false;                 ///< the result is the one without ref_rpm
  std::string reason;                   ///< why the second run was made
  std::vector<std::string> otherModel;  ///< the final model of the run whose result is not shown
  double otherError = 0.0;
  std::string otherVerdict;
  std::string otherRef;  ///< "with ref_rpm" or "without ref_rpm": which run that was
};

struct AnalysisResult {
  std::size_t samples = 0;
  bool refInLog = false;  ///< the log has ref_rpm
  std::string refNote;    ///< why ref_rpm was not used, if it was not
  RefRerun rerun;         ///< the second diagnosis without ref_rpm, if it ran
  int initialDof = 0;
  int finalDof = 0;
  int pulsesPerRev = 0;
  double tsSec = 0.0;
  bool hasRef = false;
  std::vector<std::string> model;  ///< the model compared (user effects)
  Evaluation initial;              ///< the model before diagnosis
  std::vector<effects::FittedParam> initialParams;
  Location where;  ///< where the initial model fails
  SpeedCheck speed;
  std::vector<Step> steps;
  std::vector<std::string> finalModel;
  Evaluation final;
  Location whereFinal;
  std::vector<std::pair<std::string, std::vector<effects::FittedParam>>> finalParams;
  bool failure = false;  ///< the initial model does not reach its noise floor
  bool explained = false;
  std::string missingEffect;  ///< first accepted effect, "" if none
  std::string verdict;
  /// Set when a fitted jitter's sigma is an implausibly large part of a pulse spacing: the jitter
  /// may stand in for a pattern the library does not have (said in the verdict as a caution).
  std::string jitterCaution;
  double errorAfter = 0.0;         ///< error with the first step's best candidate
  std::vector<double> offsetsDeg;  ///< final fitted pulse offsets (deg), if any
  std::string offsetsEffect;       ///< the effect that places them (its term's trait), or ""
  std::vector<double> offsetErrDeg;
  std::vector<double> counts;  ///< for plots: observed, initial and final predictions
  std::vector<double> predictedInitial;
  std::vector<double> predictedFinal;
  std::vector<double> speedRpmFinal;
  std::vector<double> nllInitial;
  std::vector<double> nllFinal;
  std::vector<double> t;
};

/// Runs compare (+ locate, speed check) and, if asked, the diagnosis loop. Returns "" or an error.
/// With ref_rpm the model predicts from it; if the failure stays unexplained and the counts alone
/// explain the log much better (BIC), ref_rpm is judged not to describe the wheel (e.g. it holds
/// aliased samples of a fast ripple) and the result without it is returned, with refNote.
std::string analyze(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out);

/// Where a model fails, from its evaluation (src/analysis/locate.cpp).
Location locate(const Observations& obs, const Evaluation& ev);

/// A spectral line in words: its frequency, its height above the background, and the revolution
/// harmonic it is (or the alias of), if any. inHz: the frequency in Hz first, else in cycles/rev.
/// pulsesPerRev > 0 names a multiple of the pulse frequency as the counts' quantisation pattern.
std::string describeLine(const SpectralLine& l, bool inHz, int pulsesPerRev = 0);

}  // namespace rwtacho::analysis
