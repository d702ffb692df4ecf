// The analysis engine: predicts a count log under a model (the paper's pulse count model plus
// effect terms), scores it with the exact log-likelihood, and fits the model's linear structure.
//
// The prediction (docs/analysis.md):
//   * the wheel angle u_n at each sample boundary, in pulse spacings: a base (one constant speed
//     fitted to the counts, or the integral of ref_rpm) plus the terms' linear bases;
//   * the true number of pulses A_n passed by boundary n: pulse j sits at j + d_(j mod P), so
//     A_n = max{ j : j + d_(j mod P) <= u_n } (the half-open convention of SUMMARY.md), spread by
//     boundary jitter when a jitter term is present (the emission);
//   * the logged count c_n = A_n - A_(n-1) - delta_n, with delta_n from the slip channels (missed,
//     spurious pulses), plus a floor probability of an unexplained slip.
// The forward algorithm over A_n gives the exact log-likelihood of all counts together; its
// per-sample terms -log p(c_n | c_1..c_(n-1)) are what the report locates in time, speed, phase.
//
// Fitting the structure: the most likely path of A_n (Viterbi) brackets u_n between two pulse
// positions, pos(A_n) <= u_n < pos(A_n + 1); a squared-hinge least-squares fit of the linear
// trajectory parameters to those brackets, and per-pulse interval fits of the offsets d_k to the
// same brackets (the "C(n) brackets each pulse" idea), alternate until the path is stable.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::analysis {

/// A count log as the engine sees it.
struct Observations {
  int pulsesPerRev = 0;
  double tsSec = 0.0;
  std::vector<double> t;             ///< sample end times (nominal), seconds, increasing
  std::vector<std::int64_t> counts;  ///< pulses counted in (t - Ts, t]
  std::vector<double> refRpm;        ///< true speed per sample, or empty
  bool hasRef() const { return !refRpm.empty(); }
  std::size_t size() const { return t.size(); }
  /// Samples [first, first + n) as their own log.
  Observations slice(std::size_t first, std::size_t n) const;
};

struct EngineOptions {
  double emissionFloor = 1e-6;  ///< probability of a boundary the model cannot explain
  double slipFloor = 1e-6;      ///< probability of an unexplained count jump (per sample)
  int maxStructureIterations = 8;
  /// The forward/Viterbi window spans the whole slip table (the mean slip plus its spread either
  /// side of zero) instead of the slip's spread about its mean: for tests of the narrow window.
  bool fullSlipWindow = false;
};

/// Per-sample results of evaluating the current model.
struct Evaluation {
  double logLikelihood = 0.0;     ///< nats, whole log
  double meanNll = 0.0;           ///< the error metric: -logLikelihood / N, nats per sample
  double outsideFraction = 0.0;   ///< samples whose count the model gave probability < 1e-3
  double noiseFloor = -1.0;       ///< expected meanNll if the model were true (entropy rate), or -1
  std::vector<double> nll;        ///< -log p(c_n | c_1..c_(n-1))
  std::vector<double> predicted;  ///< expected logged count per sample
  /// The model's pulse index at the sample's end boundary (its noise-free prediction of A_n, mod P):
  /// the bin a sample's wheel phase is tested in. Not the MAP path's A_n, which a jitter moves across
  /// a pulse exactly in the samples whose counts flip (binning by it would sort those samples into
  /// bins of their own and make random flips look tied to the wheel phase).
  std::vector<std::int64_t> pulseIndex;
  std::vector<double> phiRemFrac;             ///< fractional part of the sample's angle, u_n - u_(n-1)
  std::vector<double> speedRpm;               ///< model speed at the sample's end
  std::vector<double> revolutions;            ///< wheel revolutions at the sample's end (u_n / P)
  std::vector<double> entropy;                ///< each sample's own expected nll (with the noise floor), or empty
  std::vector<std::int64_t> truePulses;       ///< A_n - A_(n-1) on the MAP path: pulses the wheel passed
  std::vector<std::int64_t> slip;             ///< (A_n - A_(n-1)) - count on the MAP path: > 0 lost, < 0 extra
  std::vector<double> expectedSlip;           ///< the slip channels' expected |delta| per sample (0 without one)
  std::int64_t pathStart = 0;                 ///< A at the first sample's start boundary (MAP path)
  std::vector<std::int64_t> predictedPulses;  ///< the model's noise-free pulses per sample (before slips)
  std::int64_t predictedStart = 0;            ///< the model's noise-free A at the first sample's start
  double startAngle = 0.0;                    ///< u at the first sample's start boundary, pulse spacings
};

struct Design;  // the column layout of the linear trajectory (src/analysis/engine_impl.hpp)

class Engine final : public effects::FitContext {
 public:
  explicit Engine(const Observations& obs, EngineOptions opt = {});
  ~Engine() override;

  /// The model's terms (the effects added to the paper model). The engine owns them.
  void setTerms(std::vector<std::unique_ptr<effects::ModelTerm>> terms);
  const std::vector<std::unique_ptr<effects::ModelTerm>>& terms() const { return terms_; }
  /// A deep copy of the terms (for trying candidates).
  std::vector<std::unique_ptr<effects::ModelTerm>> cloneTerms() const;

  /// A new engine on the same log with these terms, starting from this engine's fitted state
  /// (trajectory, pulse offsets, most likely path): the warm start for trying a candidate.
  std::unique_ptr<Engine> fork(std::vector<std::unique_ptr<effects::ModelTerm>> terms) const;

  /// Fits the whole model: structure, then each non-fixed term in turn, twice round.
  void fitAll();
  /// Scores the current model sample by sample. withNoiseFloor also computes the entropy rate.
  Evaluation evaluate(bool withNoiseFloor = false);
  /// Free parameters of the whole model (base + terms), for BIC.
  int degreesOfFreedom() const;
  const Observations& observations() const { return obs_; }

  // ---- FitContext ----
  int pulsesPerRev() const override { return obs_.pulsesPerRev; }
  double tsSec() const override { return obs_.tsSec; }
  bool hasReference() const override { return obs_.hasRef(); }
  std::size_t samples() const override { return obs_.size(); }
  const std::vector<std::int64_t>& counts() const override { return obs_.counts; }
  const std::vector<double>& referenceRpm() const override { return obs_.refRpm; }
  double logLikelihood() override;
  double refitStructure() override;
  double refitStructureQuick(int iterations) override;
  void restartStructure() override;
  std::unique_ptr<effects::StructureSnapshot> saveStructure() const override;
  void restoreStructure(const effects::StructureSnapshot& s) override;
  const std::vector<double>& trajectory() const override { return u_; }
  const std::vector<double>& speed() const override { return speed_; }
  const std::vector<double>& offsets() const override { return offsets_; }
  const std::vector<double>& offsetErrors() const override { return offsetErr_; }
  const std::vector<double>& bracketResiduals() const override { return bracketResid_; }
  void slipCounts(std::int64_t& lost, std::int64_t& extra) const override;
  double truePulses() const override;
  /// A copy of this engine (its whole fitted state) and its terms, for a restarted start beside the
  /// current one: only inside the fit threads with a second thread (fit_threads.hpp), and only when
  /// a restarted structure fit reads nothing of the current fit but the order of its phase scan
  /// (restartReadsNothing()).
  std::unique_ptr<effects::FitContext> forkForRestart(const effects::ModelTerm& self,
                                                      effects::ModelTerm*& selfCopy) override;
  /// forkForRestart() without its restartReadsNothing() test (FitContext::forkForEvaluation()).
  std::unique_ptr<effects::FitContext> forkForEvaluation(const effects::ModelTerm& self,
                                                         effects::ModelTerm*& selfCopy) override;
  void runBeside(const std::function<void()>& here, const std::function<void()>& beside) override;
  void adoptStructure(effects::FitContext& fork) override;
  double logLikelihoodBoundForAccepted(const MostAcceptedEdges& mostAccepted) override;
  /// True when restartStructure() and a structure fit after it read nothing of the current fit
  /// (so they give the same result from any fitted state): no trajectory basis (a cold fit starts
  /// from the bases' coefficients and evaluates them on the previous trajectory) and a start that
  /// lays a whole new trajectory (the reference's phase scan, or without a reference the
  /// progressive start; a short log without a reference starts from the counts' path, whose hinge
  /// fit falls back on the previous trajectory when it fails).
  bool restartReadsNothing() const;

  struct Impl;  // opaque: the engine's internal state (src/analysis/engine_impl.hpp)

 private:
  struct StructureState {
    std::vector<double> theta;
    std::vector<std::int64_t> path;
    bool haveTheta;
    bool havePath;
    double uShift;
    std::vector<double> u, speed, offsets, offsetErr, resid;
    std::vector<std::int64_t> countsEff, acceptedBefore, accepted;
    std::int64_t acceptedBase;
  };
  StructureState saveState() const;
  void restoreState(const StructureState& st);
  double structureLoop(const Design& d, bool anneal);
  /// Recomputes the trajectory and everything derived from it for the current parameters.
  void refresh();
  /// The same when the structure is fitted for the current layout; false (nothing done) if not.
  bool refreshFitted();
  bool converged_ = false;  ///< the last structure loop ended because the path stopped changing
  /// Without a reference speed, a constant-speed phase and speed good to a fraction of a pulse
  /// over the whole log: fitted on a short start of the log, then on 4x longer starts, each
  /// seeded by the last (a slip-tolerant path needs a trajectory already close).
  void progressiveStart();
  /// With a reference speed: the reference's trajectory at the best phase, and its path.
  void referenceStart();
  /// The log-likelihood of u = u0 + nu (t - t_0) (structure floors), changing nothing else.
  double scoreTrajectory(double u0, double nuPerSec);
  /// Sets u = u0 + nu (t - t_0) and the most likely path under it.
  void seedTrajectory(double u0, double nuPerSec);
  Observations obs_;
  EngineOptions opt_;
  std::vector<std::unique_ptr<effects::ModelTerm>> terms_;
  std::unique_ptr<Impl> impl_;
  std::vector<double> u_;
  std::vector<double> speed_;
  std::vector<double> offsets_;
  std::vector<double> offsetErr_;
  std::vector<double> bracketResid_;
};

/// Builds a term for every effect name (the effect's makeTerm()); nullptr if it has none.
std::unique_ptr<effects::ModelTerm> makeTerm(const std::string& effectName);

}  // namespace rwtacho::analysis
