#include "verdict.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "claim_checks.hpp"
#include "diagnosis_figures.hpp"
#include "diagnosis_run.hpp"

namespace rwtacho::analysis {

namespace {

/// The candidates of every step that `flag` marks, comma-separated.
template <typename Flag>
std::string candidatesWhere(const AnalysisResult& out, Flag flag) {
  std::string s;
  for (const Step& st : out.steps) {
    for (const Candidate& c : st.candidates) {
      if (flag(c)) {
        s += (s.empty() ? "" : ", ") + c.effect;
      }
    }
  }
  return s;
}

/// No effect accepted though the model fails: why, and where the residual lives.
void wordUnexplained(const AnalyzeOptions& opt, const AnalysisResult& out, std::ostringstream& v) {
  const std::string rejected = candidatesWhere(out, [](const Candidate& c) { return c.contradicted; });
  const std::string refitOnly = candidatesWhere(out, [](const Candidate& c) { return c.notOwnGain; });
  if (rejected.empty() && !refitOnly.empty()) {
    v << "no candidate effect explains the failure: " << refitOnly << " gain delta BIC above " << opt.acceptDeltaBic
      << " only by refitting the model's other terms, not by their own (see the evidence). Where the residual "
         "lives: "
      << out.whereFinal.summary;
  } else if (!rejected.empty()) {
    v << "no library effect explains the failure: " << rejected
      << " would lower the error but call it random, and the log contradicts that (see the evidence); the "
         "missing effect is not in the library, or a library effect's fit did not find it (each candidate's "
         "figures are in the diagnosis). Where the residual lives: "
      << out.whereFinal.summary;
  } else {
    v << "no candidate effect explains the failure (best: "
      << (out.steps.empty() || out.steps.front().candidates.empty() ? std::string("none")
                                                                    : out.steps.front().candidates.front().effect)
      << ", delta BIC below " << opt.acceptDeltaBic << "); the missing effect is not in the library, or it shows "
      << "in too few samples of this log for a candidate's gain to be strong evidence ("
      << static_cast<long long>(std::llround(out.initial.outsideFraction * static_cast<double>(out.samples)))
      << " samples outside the predicted set). Where the residual lives: " << out.whereFinal.summary;
  }
}

/// The accepted effects in order, each with those the log cannot tell from it.
void wordAdded(const AnalyzeOptions& opt, const AnalysisResult& out, std::ostringstream& v) {
  v << "missing effect: ";
  bool firstAdded = true;
  for (const Step& st : out.steps) {
    if (st.added.empty()) {
      continue;
    }
    v << (firstAdded ? "" : ", then ") << st.added;
    firstAdded = false;
    if (!st.aliasText.empty()) {
      // no silent pick: an effect the log cannot tell from the accepted one is named beside it
      v << " (or ";
      for (std::size_t k = 0; k < st.aliasText.size(); ++k) {
        v << (k == 0 ? "" : " or ") << st.aliasText[k];
      }
      v << ": this log cannot tell them apart, the evidence between them is below the " << opt.acceptDeltaBic
        << " of delta BIC that strong evidence needs; " << st.added << " is named first only for its higher "
        << "figure or its place in the library's order)";
    }
  }
  v << "; error " << out.initial.meanNll << " -> " << out.final.meanNll << " nats/sample (noise floor "
    << out.final.noiseFloor << ")";
}

/// LOCATE on what is left: each breakdown with material structure, or "" (then the model may be
/// the whole story).
std::string structureLeft(const AnalysisResult& out) {
  std::string left;
  for (const StructureTest& t : out.whereFinal.tests) {
    if (t.structured && t.structuredNats > kMaterialStructureNats) {
      std::ostringstream o;
      o.precision(3);
      o << "by " << t.breakdown << " (" << structureFigure(t) << ", " << t.structuredNats
        << " nats/sample above the mean)";
      left += (left.empty() ? "" : ", ") + o.str();
    }
  }
  return left;
}

/// A jitter whose sigma is a large part of a pulse spacing may stand in for a deterministic
/// pattern the library does not have: said, but it does not decide (kImplausibleJitterSpacings).
std::string jitterStandIn(const AnalysisResult& out) {
  std::string standIn;
  const double spacingDeg = 360.0 / out.pulsesPerRev;
  for (const auto& [name, ps] : out.finalParams) {
    for (const auto& p : ps) {
      if (p.key == "sigma_angle" && p.value > kImplausibleJitterSpacings * spacingDeg) {
        std::ostringstream o;
        o.precision(3);
        o << name << "'s sigma of " << p.value << " deg is " << p.value / spacingDeg
          << " of a pulse spacing, more than the timing noise of a tacho pickup or an OBC timer usually is: "
             "if the hardware cannot be this noisy, the jitter stands in for a pattern the library does not have";
        standIn += (standIn.empty() ? "" : "; ") + o.str();
      }
    }
  }
  return standIn;
}

}  // namespace

void wordVerdict(const AnalyzeOptions& opt, AnalysisResult& out) {
  std::ostringstream v;
  v.precision(4);
  if (!out.failure) {
    v << "the model (" << modelName(out.model) << ") already explains the log: error " << out.initial.meanNll
      << " nats/sample at its noise floor " << out.initial.noiseFloor
      << "; no effect is missing (an effect that changes no count, or too few, at this speed and length, such "
         "as a counter that never reaches its wrap or a jitter far below a pulse spacing, is not detectable in "
         "this log)";
    if (opt.diagnose && !out.steps.empty() && !out.steps.front().candidates.empty()) {
      v << " (best candidate " << out.steps.front().candidates.front().effect << ", delta BIC "
        << out.steps.front().candidates.front().deltaBic << ", not needed)";
    }
    out.explained = false;
  } else if (!opt.diagnose) {
    v << "the model (" << modelName(out.model) << ") does not explain the log: error " << out.initial.meanNll
      << " nats/sample against a noise floor of " << out.initial.noiseFloor << "; run with --diagnose";
  } else if (out.missingEffect.empty()) {
    wordUnexplained(opt, out, v);
    out.explained = false;
  } else {
    out.explained = excess(out.final) <= std::max(kExplainedExcessFraction * excess(out.initial), kExplainedExcessNats);
    wordAdded(opt, out, v);
    const std::string left = structureLeft(out);
    const std::string standIn = jitterStandIn(out);
    if (!left.empty()) {
      out.explained = false;
      v << "; NOT explained: structure remains in what is left, " << left << " (LOCATE again, below)";
    } else if (!out.explained) {
      v << "; part of the failure remains unexplained";
    }
    if (!standIn.empty()) {
      v << "; caution: " << standIn;
    }
    out.jitterCaution = standIn;
  }
  out.verdict = v.str();
}

}  // namespace rwtacho::analysis
