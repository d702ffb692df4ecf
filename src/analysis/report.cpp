// The terminal report of an analysis (report.hpp's textReport): what a wheel engineer reads.
#include "rwtacho/analysis/report.hpp"

#include <cmath>
#include <sstream>

#include "report_number.hpp"

namespace rwtacho::analysis {

namespace {

std::string modelName(const std::vector<std::string>& v) {
  std::string s = "paper";
  for (const auto& x : v) {
    s += " + " + x;
  }
  return s;
}

std::string paramsText(const std::vector<effects::FittedParam>& ps, std::size_t maxItems = 6) {
  std::string s;
  std::size_t shown = 0;
  for (const auto& p : ps) {
    if (shown == maxItems) {
      s += " ...";
      break;
    }
    s += (s.empty() ? "" : ", ") + p.key + "=" + reportNumber(p.value);
    if (p.uncertainty >= 0.0) {
      s += "+-" + reportNumber(p.uncertainty, 2);
    }
    if (p.unit != "-" && !p.unit.empty()) {
      s += " " + p.unit;
    }
    ++shown;
  }
  return s;
}

void binTable(std::ostringstream& o, const char* title, const char* unit, const std::vector<Bin>& bins,
              std::size_t maxRows = 20) {
  o << "  " << title << " (mean error, nats/sample; % outside):\n";
  std::size_t shown = 0;
  for (const Bin& b : bins) {
    if (b.samples == 0) {
      continue;
    }
    if (++shown > maxRows) {
      o << "    ...\n";
      break;
    }
    o << "    " << reportNumber(b.lo, 5) << " .. " << reportNumber(b.hi, 5) << " " << unit << ": "
      << reportNumber(b.meanError, 3) << "  (" << reportNumber(b.outside * 100.0, 3) << " %, " << b.samples
      << " samples)\n";
  }
}

void worstText(std::ostringstream& o, const Location& l) {
  if (!l.concentrated) {
    return;
  }
  o << "  worst samples (time, logged count, predicted count, error):\n";
  for (const WorstSample& w : l.worst) {
    o << "    t = " << reportNumber(w.t, 7) << " s: logged " << w.count << ", predicted "
      << reportNumber(w.predicted, 4) << ", " << reportNumber(w.error, 3) << " nats\n";
  }
}

void locateText(std::ostringstream& o, const Location& l, bool failure, int pulsesPerRev) {
  o << "  " << l.summary << "\n";
  if (!failure) {
    return;
  }
  o << "  tests against \"no structure\" (the error less the model's own expected error, by bin; structure at p < "
    << reportNumber(kStructurePValue) << "):\n";
  for (const StructureTest& t : l.tests) {
    o << "    " << t.breakdown << ": ";
    if (!t.tested) {
      o << "one value only, not tested\n";
    } else {
      o << "chi-square " << reportNumber(t.chi2, 4) << " on " << t.dof << " dof, p = " << reportNumber(t.pValue, 2)
        << (t.structured ? ": structure" : ": no structure") << "\n";
    }
  }
  worstText(o, l);
  binTable(o, "by time", "s", l.byTime);
  binTable(o, "by speed", "rpm", l.bySpeed, 10);
  o << "  by wheel phase: pulse k = the k-th pulse after the fitted phase at the log's start, modulo P (there is no "
       "index pulse: the numbering is this log's own); its angle is the nominal angle the wheel turns from the "
       "first sample's start boundary until pulse k passes\n";
  o << "  by wheel phase (pulse index at the sample's end) (mean error, nats/sample; % outside):\n";
  for (std::size_t k = 0; k < l.byPulse.size(); ++k) {
    const Bin& b = l.byPulse[k];
    if (b.samples == 0) {
      continue;
    }
    o << "    pulse " << k;
    if (k < l.pulseAngleDeg.size()) {
      o << " (at " << reportNumber(l.pulseAngleDeg[k], 4) << " deg)";
    }
    o << ": " << reportNumber(b.meanError, 3) << "  (" << reportNumber(b.outside * 100.0, 3) << " %, " << b.samples
      << " samples)\n";
  }
  binTable(o, "by phi_rem", "deg", l.byPhiRem, 10);
  o << "  residual spectrum, lines above its background (false alarm < 0.01 over the spectrum):";
  if (l.lines.empty()) {
    o << " none\n";
  } else {
    o << "\n";
    for (const auto& x : l.lines) {
      o << "    " << describeLine(x, false, pulsesPerRev) << "\n";
    }
  }
  o << "  wheel angle error (cumulative count residual) spectrum, lines above its background:";
  if (l.angleLines.empty()) {
    o << " none (a smooth spectrum, e.g. the red noise of a random walk, has no line)\n";
  } else {
    o << "\n";
    for (const auto& x : l.angleLines) {
      o << "    " << describeLine(x, true, pulsesPerRev) << "\n";
    }
  }
}

}  // namespace

std::string textReport(const AnalysisResult& r, const std::string& logName) {
  std::ostringstream o;
  o << "rwtacho analyze: " << logName << "\n";
  o << "  " << r.samples << " samples, P = " << r.pulsesPerRev << " pulses/rev, Ts = " << reportNumber(r.tsSec)
    << " s, " << (r.hasRef ? "with ref_rpm (the model predicts from it)" : "no ref_rpm (the model fits the speed)")
    << "\n";
  o << "  error metric: mean negative log-likelihood of the counts, nats per sample (lower is better; 0 = every "
       "count predicted with certainty)\n";
  if (!r.refNote.empty()) {
    o << "  note: " << r.refNote << "\n";
  }
  if (r.rerun.ran) {
    o << "  note: a second diagnosis ran without ref_rpm: " << r.rerun.reason << ".\n";
    o << "    shown below: the run " << (r.rerun.adopted ? "without" : "with") << " ref_rpm; the other run ("
      << r.rerun.otherRef << ") gave model " << modelName(r.rerun.otherModel) << ", error "
      << reportNumber(r.rerun.otherError) << " nats/sample: " << r.rerun.otherVerdict << "\n";
  }
  o << "\n";

  o << "COMPARE  model: " << modelName(r.model) << "\n";
  o << "  error " << reportNumber(r.initial.meanNll) << " nats/sample   noise floor "
    << reportNumber(r.initial.noiseFloor)
    << "   samples outside the predicted set: " << reportNumber(r.initial.outsideFraction * 100.0, 3) << " %\n";
  if (!r.initialParams.empty()) {
    o << "  fitted: " << paramsText(r.initialParams) << "\n";
  }
  const SpeedCheck& s = r.speed;
  o << "  speed from each count (w_M) against " << (s.againstReference ? "ref_rpm" : "the fitted speed") << ": mean "
    << reportNumber(s.meanErrorRpm) << " rpm, rms " << reportNumber(s.rmsErrorRpm) << " rpm, max |err| "
    << reportNumber(s.maxAbsErrorRpm) << " rpm\n";
  o << "    within eq 12 (+-w_M,1CNT = " << reportNumber(s.oneCountRpm)
    << " rpm): " << reportNumber(s.withinEq12 * 100.0, 5)
    << " %;  eq 21 (+-3 w_M,1CNT): " << reportNumber(s.withinEq21 * 100.0, 5)
    << " %;  eq 30 (+-(w_M,1CNT + w_e), w_e = " << reportNumber(s.misplacementRpm)
    << " rpm for theta_e = " << reportNumber(s.thetaEDeg, 3) << " deg): " << reportNumber(s.withinEq30 * 100.0, 5)
    << " %\n\n";

  o << "LOCATE  where the model fails\n";
  locateText(o, r.where, r.failure, r.pulsesPerRev);
  if (!r.whereFinal.summary.empty() && !r.steps.empty() && !r.finalModel.empty() && r.finalModel != r.model) {
    o << "LOCATE again on what is left (model " << modelName(r.finalModel) << ")\n";
    o << "  " << r.whereFinal.summary << "\n";
    worstText(o, r.whereFinal);
  }
  o << "\n";

  if (!r.steps.empty()) {
    o << "DIAGNOSE  candidate effects, best first (delta BIC > 10: the effect is needed)\n";
    for (std::size_t i = 0; i < r.steps.size(); ++i) {
      const Step& st = r.steps[i];
      o << "  step " << (i + 1) << ": model " << modelName(st.model) << ", error " << reportNumber(st.errorBefore)
        << "\n";
      for (const Candidate& c : st.candidates) {
        o << "    " << (c.accepted ? "* " : "  ") << c.effect << ": error " << reportNumber(c.error) << ", delta BIC "
          << reportNumber(c.deltaBic, 5) << " (+" << c.extraDof << " params)";
        if (c.accepted || c.contradicted || c.notOwnGain || &c == &st.candidates.front()) {
          o << "\n        " << paramsText(c.params);
          o << "\n        evidence: " << c.evidence;
        }
        o << "\n";
      }
      if (!st.note.empty()) {
        o << "    note: " << st.note << "\n";
      }
      if (!st.added.empty()) {
        o << "    added " << st.added << ": error " << reportNumber(st.errorBefore) << " -> "
          << reportNumber(st.errorAfter) << " nats/sample (noise floor " << reportNumber(st.noiseFloorAfter)
          << "), outside " << reportNumber(st.outsideBefore * 100.0, 3) << " % -> "
          << reportNumber(st.outsideAfter * 100.0, 3) << " %\n";
      } else {
        bool rejected = false;
        bool refitOnly = false;
        bool blockNoise = false;
        for (const Candidate& c : st.candidates) {
          rejected = rejected || c.contradicted;
          refitOnly = refitOnly || c.notOwnGain;
          blockNoise = blockNoise || (c.blockNoise && c.deltaBic > 10.0);
        }
        o << (rejected     ? "    no candidate accepted: those with delta BIC > 10 make a claim the log contradicts"
              : refitOnly  ? "    no candidate accepted: those with delta BIC > 10 gain it only by refitting the model"
              : blockNoise ? "    no candidate accepted: those with delta BIC > 10 have it only scaled up from the "
                             "screen block, where their gain is no evidence (see the note)"
                           : "    no candidate is needed (delta BIC <= 10)")
          << (rejected && refitOnly ? " or gain it only by refitting the model" : "") << "\n";
      }
    }
    o << "\n  error at each step:";
    o << " " << reportNumber(r.initial.meanNll);
    for (const Step& st : r.steps) {
      if (!st.added.empty()) {
        o << " -> " << reportNumber(st.errorAfter) << " (+" << st.added << ")";
      }
    }
    o << "\n";
    if (!r.finalParams.empty()) {
      o << "  final model " << modelName(r.finalModel) << ":\n";
      for (const auto& [name, ps] : r.finalParams) {
        o << "    " << name << ": " << paramsText(ps, 8) << "\n";
      }
    }
    if (!r.offsetsDeg.empty()) {
      o << "  pulse offsets (deg, relative to their mean):";
      for (std::size_t k = 0; k < r.offsetsDeg.size(); ++k) {
        o << (k % 6 == 0 ? "\n    " : "  ") << "d" << k << "=" << reportNumber(r.offsetsDeg[k], 3);
        if (r.offsetErrDeg[k] >= 0.0) {
          o << "+-" << reportNumber(r.offsetErrDeg[k], 2);
        }
      }
      o << "\n";
    }
    o << "\n";
  }
  o << "VERDICT  " << r.verdict << "\n";
  return o.str();
}

}  // namespace rwtacho::analysis
