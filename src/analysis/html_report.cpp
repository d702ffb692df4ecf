#include "rwtacho/analysis/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rwtacho/analysis/svg_chart.hpp"
#include "rwtacho/io/atomic_file.hpp"

namespace rwtacho::analysis {

namespace {

const char* kBefore = "#1f77b4";
const char* kAfter = "#d62728";
const char* kTrue = "#2ca02c";
const char* kGrey = "#7f7f7f";

ChartSeries series(const std::string& name, ChartSeries::Style style, const std::string& color) {
  ChartSeries s;
  s.name = name;
  s.style = style;
  s.color = color;
  return s;
}

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) {
    return "n/a";
  }
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

std::string h(const std::string& s) { return escapeXml(s); }

std::string modelName(const std::vector<std::string>& v) {
  std::string s = "paper";
  for (const auto& x : v) {
    s += " + " + x;
  }
  return s;
}

std::string withError(const effects::FittedParam& p) {
  std::string s = fmt(p.value);
  if (p.uncertainty >= 0.0) {
    s += " &plusmn; " + fmt(p.uncertainty, 2);
  }
  return s;
}

std::string paramsCell(const std::vector<effects::FittedParam>& ps, std::size_t maxItems = 4) {
  std::string s;
  for (std::size_t i = 0; i < ps.size() && i < maxItems; ++i) {
    s += (i == 0 ? "" : ", ") + h(ps[i].key) + " = " + withError(ps[i]) +
         (ps[i].unit.empty() || ps[i].unit == "-" ? "" : " " + h(ps[i].unit));
  }
  return ps.size() > maxItems ? s + ", &hellip;" : s;
}

ChartSeries binSeries(const std::string& name, const std::vector<Bin>& bins, const char* color, bool byIndex) {
  ChartSeries s;
  s.name = name;
  s.color = color;
  s.style = byIndex ? ChartSeries::Style::Bars : ChartSeries::Style::Line;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    if (bins[i].samples == 0) {
      continue;
    }
    s.x.push_back(byIndex ? static_cast<double>(i) : 0.5 * (bins[i].lo + bins[i].hi));
    s.y.push_back(bins[i].meanError);
  }
  return s;
}

/// The keys of the per-pulse parameters (FittedParam::perPulse) the final model's `effect` reports.
std::vector<std::string> perPulseKeys(const AnalysisResult& r, const std::string& effect) {
  std::vector<std::string> keys;
  for (const auto& [name, ps] : r.finalParams) {
    for (const auto& p : ps) {
      if (name == effect && p.perPulse) {
        keys.push_back(p.key);
      }
    }
  }
  return keys;
}

// The true offsets (the truth of the effect that places the pulses, under the keys of its
// per-pulse parameters), mean removed, cyclically shifted to match the fitted ones best: the
// counts do not know which pulse the simulator called number 0.
std::vector<double> alignedTrueOffsets(const TrueEffects& truth, const std::string& effect,
                                       const std::vector<std::string>& keys, const std::vector<double>& fitted,
                                       int& shiftOut) {
  const std::size_t p = fitted.size();
  if (keys.size() != p) {
    return {};
  }
  std::vector<double> t(p, NAN);
  for (std::size_t k = 0; k < p; ++k) {
    const double* v = findTrue(truth, effect, keys[k]);
    if (v == nullptr) {
      return {};
    }
    t[k] = *v;
  }
  double mean = 0.0;
  for (double v : t) {
    mean += v / static_cast<double>(p);
  }
  double best = INFINITY;
  std::vector<double> out;
  for (std::size_t s = 0; s < p; ++s) {
    double ss = 0.0;
    for (std::size_t k = 0; k < p; ++k) {
      const double d = t[(k + s) % p] - mean - fitted[k];
      ss += d * d;
    }
    if (ss < best) {
      best = ss;
      shiftOut = static_cast<int>(s);
      out.assign(p, 0.0);
      for (std::size_t k = 0; k < p; ++k) {
        out[k] = t[(k + s) % p] - mean;
      }
    }
  }
  return out;
}

const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:0 auto;max-width:1000px;padding:16px;color:#222}"
    "h1{font-size:22px}h2{font-size:18px;border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:28px}"
    "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;"
    "vertical-align:top;font-size:13px}th{background:#f3f3f3}tr.accepted td{background:#eaf6ea;font-weight:600}"
    ".verdict{padding:12px 16px;border-radius:6px;font-size:16px;margin:12px 0}"
    ".verdict.explained{background:#e6f4e6;border:1px solid #7c7}.verdict.failing{background:#fdecea;border:1px solid "
    "#e99}.verdict.fine{background:#eef3fb;border:1px solid #9bd}.note{color:#555;font-size:13px}"
    "svg.chart{display:block;margin:8px 0;max-width:100%;height:auto}code{background:#f3f3f3;padding:0 3px}";

const char* kScript =
    "(function(){var s=document.querySelectorAll('svg.chart'),ok=0;for(var i=0;i<s.length;i++){var "
    "b=s[i].getBBox();if(b.width>0&&b.height>0){ok++;}}document.body.setAttribute('data-charts',String(s.length));"
    "document.body.setAttribute('data-charts-drawn',String(ok));})();";

}  // namespace

std::string htmlReport(const AnalysisResult& r, const std::string& logName, const TrueEffects& truth) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src "
       "'unsafe-inline'; script-src 'unsafe-inline'\">\n"
    << "<title>rwtacho analyze: " << h(logName) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n";
  o << "<h1>rwtacho analyze: <code>" << h(logName) << "</code></h1>\n";
  o << "<p>" << r.samples << " samples, P = " << r.pulsesPerRev << " pulses/rev, Ts = " << fmt(r.tsSec) << " s, "
    << (r.hasRef ? "with ref_rpm (the model predicts from it)" : "no ref_rpm (the model fits the speed)")
    << ". Error metric: the mean negative log-likelihood of the counts, nats per sample (lower is better; 0: every "
       "count predicted with certainty).</p>\n";
  if (!r.refNote.empty()) {
    o << "<p class=\"note\">Note: " << h(r.refNote) << "</p>\n";
  }
  // ---- verdict
  const char* cls = r.explained ? "explained" : r.failure ? "failing" : "fine";
  o << "<h2>Verdict</h2>\n<div id=\"verdict\" class=\"verdict " << cls << "\" data-explained=\""
    << (r.explained ? "true" : "false") << "\" data-missing-effect=\"" << h(r.missingEffect) << "\">" << h(r.verdict)
    << "</div>\n";
  // ---- compare
  const SpeedCheck& s = r.speed;
  o << "<h2>Compare</h2>\n<table id=\"compare\"><tr><th></th><th>before (" << h(modelName(r.model))
    << ")</th><th>after (" << h(modelName(r.finalModel)) << ")</th></tr>\n"
    << "<tr><td>error, nats/sample</td><td>" << fmt(r.initial.meanNll) << "</td><td>" << fmt(r.final.meanNll)
    << "</td></tr>\n<tr><td>noise floor, nats/sample</td><td>" << fmt(r.initial.noiseFloor) << "</td><td>"
    << fmt(r.final.noiseFloor) << "</td></tr>\n<tr><td>samples outside the predicted set</td><td>"
    << fmt(100.0 * r.initial.outsideFraction, 3) << " %</td><td>" << fmt(100.0 * r.final.outsideFraction, 3)
    << " %</td></tr>\n<tr><td>free parameters</td><td>" << r.initialDof << "</td><td>" << r.finalDof
    << "</td></tr>\n</table>\n";
  if (!r.initialParams.empty()) {
    o << "<p>Fitted before: " << paramsCell(r.initialParams, 8) << "</p>\n";
  }
  o << "<p>Speed from each count (w<sub>M</sub>) against " << (s.againstReference ? "ref_rpm" : "the fitted speed")
    << ": mean " << fmt(s.meanErrorRpm) << " rpm, rms " << fmt(s.rmsErrorRpm) << " rpm, max |error| "
    << fmt(s.maxAbsErrorRpm) << " rpm; within eq 12 (&plusmn;w<sub>M,1CNT</sub> = " << fmt(s.oneCountRpm)
    << " rpm): " << fmt(100.0 * s.withinEq12, 5) << " %, eq 21: " << fmt(100.0 * s.withinEq21, 5)
    << " %, eq 30 (w<sub>e</sub> = " << fmt(s.misplacementRpm) << " rpm for theta_e = " << fmt(s.thetaEDeg, 3)
    << " deg): " << fmt(100.0 * s.withinEq30, 5) << " %.</p>\n";
  {
    Chart c;
    c.title = "Counts: logged and predicted (first samples)";
    c.xLabel = "t (s)";
    c.yLabel = "count";
    const std::size_t n = std::min<std::size_t>(r.t.size(), 100);
    ChartSeries logged = series("logged", ChartSeries::Style::Points, "#000"),
                before = series("model before", ChartSeries::Style::Steps, kBefore),
                after = series("model after", ChartSeries::Style::Steps, kAfter);
    after.dashed = true;
    for (std::size_t i = 0;
         i < n && i < r.counts.size() && i < r.predictedInitial.size() && i < r.predictedFinal.size(); ++i) {
      logged.x.push_back(r.t[i]);
      logged.y.push_back(r.counts[i]);
      before.x.push_back(r.t[i]);
      before.y.push_back(r.predictedInitial[i]);
      after.x.push_back(r.t[i]);
      after.y.push_back(r.predictedFinal[i]);
    }
    c.series = {logged, before, after};
    o << renderSvg(c);
  }
  // ---- where the model fails
  o << "<h2>Where the model fails</h2>\n<p id=\"locate\">" << h(r.where.summary) << "</p>\n";
  {
    Chart c;
    c.title = "Error by time";
    c.xLabel = "t (s)";
    c.yLabel = "nats/sample";
    c.series = {binSeries("before", r.where.byTime, kBefore, false),
                binSeries("after", r.whereFinal.byTime, kAfter, false)};
    o << renderSvg(c);
    c.title = "Error by wheel phase (pulse index at the sample's end)";
    c.xLabel = "pulse index";
    c.series = {binSeries("before", r.where.byPulse, kBefore, true),
                binSeries("after", r.whereFinal.byPulse, kAfter, true)};
    o << renderSvg(c);
    c.title = "Error by phi_rem (the paper's Fig. 8: anomalies near 0 and 360/P)";
    c.xLabel = "phi_rem (deg)";
    c.series = {binSeries("before", r.where.byPhiRem, kBefore, false),
                binSeries("after", r.whereFinal.byPhiRem, kAfter, false)};
    o << renderSvg(c);
  }
  if (!r.where.spectrumPower.empty()) {
    Chart c;
    c.title = "Spectrum of the count residual";
    c.xLabel = "cycles per revolution";
    c.yLabel = "power / mean power";
    c.logY = true;
    ChartSeries before = series("before", ChartSeries::Style::Line, kBefore),
                after = series("after", ChartSeries::Style::Line, kAfter);
    for (std::size_t i = 0; i < r.where.spectrumPower.size() && i < r.where.spectrumCyclesPerRev.size(); ++i) {
      before.x.push_back(r.where.spectrumCyclesPerRev[i]);
      before.y.push_back(r.where.spectrumPower[i] + 1e-6);
      if (i < r.whereFinal.spectrumPower.size()) {
        after.x.push_back(r.where.spectrumCyclesPerRev[i]);
        after.y.push_back(r.whereFinal.spectrumPower[i] + 1e-6);
      }
    }
    c.series = {before, after};
    o << renderSvg(c);
  }
  if (!r.where.lines.empty() || !r.where.angleLines.empty()) {
    o << "<table><tr><th>strongest lines</th><th>cycles/rev</th><th>Hz</th><th>power / mean</th></tr>\n";
    for (const auto& l : r.where.lines) {
      o << "<tr><td>count residual</td><td>" << fmt(l.perRevolution) << "</td><td>" << fmt(l.hz) << "</td><td>"
        << fmt(l.power, 3) << "</td></tr>\n";
    }
    for (const auto& l : r.where.angleLines) {
      o << "<tr><td>wheel angle error</td><td>" << fmt(l.perRevolution) << "</td><td>" << fmt(l.hz) << "</td><td>"
        << fmt(l.power, 3) << "</td></tr>\n";
    }
    o << "</table>\n";
  }
  // ---- diagnosis: every step's ranked candidates
  o << "<h2>Diagnosis: candidate effects, best first</h2>\n";
  if (r.steps.empty()) {
    o << "<p>Not run (give <code>--diagnose</code>).</p>\n";
  }
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const Step& st = r.steps[i];
    o << "<h3>Step " << (i + 1) << ": model " << h(modelName(st.model)) << ", error " << fmt(st.errorBefore)
      << " nats/sample</h3>\n<table class=\"candidates\"><tr><th>rank</th><th>effect</th><th>error</th><th>&Delta;"
         "BIC</th><th>extra params</th><th>fitted</th><th>evidence</th></tr>\n";
    for (std::size_t k = 0; k < st.candidates.size(); ++k) {
      const Candidate& c = st.candidates[k];
      o << "<tr" << (c.accepted ? " class=\"accepted\"" : "") << "><td>" << (k + 1) << "</td><td>" << h(c.effect)
        << (c.accepted ? " (added)" : "") << "</td><td>" << fmt(c.error) << "</td><td>" << fmt(c.deltaBic, 5)
        << "</td><td>" << c.extraDof << "</td><td>" << paramsCell(c.params) << "</td><td>" << h(c.evidence)
        << "</td></tr>\n";
    }
    o << "</table>\n";
    if (!st.note.empty()) {
      o << "<p class=\"note\">Note: " << h(st.note) << "</p>\n";
    }
    o << "<p>"
      << (st.added.empty() ? "No candidate is needed (&Delta;BIC &le; 10)."
                           : "Added " + h(st.added) + ": error " + fmt(st.errorBefore) + " &rarr; " +
                                 fmt(st.errorAfter) + " nats/sample (noise floor " + fmt(st.noiseFloorAfter) + ").")
      << "</p>\n";
  }
  // ---- the error falling step by step
  o << "<h2>The error, step by step</h2>\n";
  {
    Chart c;
    c.title = "Error at each step, with the model's noise floor";
    c.xLabel = "";
    c.yLabel = "nats/sample";
    ChartSeries err = series("error", ChartSeries::Style::Bars, kBefore),
                floor = series("noise floor", ChartSeries::Style::Points, kGrey);
    err.x.push_back(0.0);
    err.y.push_back(r.initial.meanNll);
    floor.x.push_back(0.0);
    floor.y.push_back(std::max(0.0, r.initial.noiseFloor));
    c.categories.push_back(modelName(r.model));
    o << "<table id=\"steps\"><tr><th>model</th><th>error</th><th>noise floor</th></tr><tr><td>"
      << h(modelName(r.model)) << "</td><td>" << fmt(r.initial.meanNll) << "</td><td>" << fmt(r.initial.noiseFloor)
      << "</td></tr>\n";
    for (const Step& st : r.steps) {
      if (st.added.empty()) {
        continue;
      }
      const double x = static_cast<double>(err.x.size());
      err.x.push_back(x);
      err.y.push_back(st.errorAfter);
      floor.x.push_back(x);
      floor.y.push_back(std::max(0.0, st.noiseFloorAfter));
      c.categories.push_back("+ " + st.added);
      o << "<tr><td>+ " << h(st.added) << "</td><td>" << fmt(st.errorAfter) << "</td><td>" << fmt(st.noiseFloorAfter)
        << "</td></tr>\n";
    }
    o << "</table>\n";
    c.series = {err, floor};
    o << renderSvg(c);
  }
  // ---- fitted parameters, with the true ones when known
  o << "<h2>Fitted parameters</h2>\n";
  if (!truth.empty()) {
    o << "<p>The log's origin records the true parameters (" << (truth.size() == 1 ? "one effect" : "its effects")
      << "); they are shown beside the fitted ones.</p>\n";
  }
  o << "<table id=\"params\"><tr><th>effect</th><th>parameter</th><th>fitted &plusmn; 1 s.e.</th><th>unit</th>"
    << (truth.empty() ? "" : "<th>true</th>") << "</tr>\n";
  for (const auto& [name, ps] : r.finalParams) {
    for (const auto& p : ps) {
      if (p.perPulse) {
        continue;  // the offsets d_k: in the chart below
      }
      o << "<tr><td>" << h(name) << "</td><td>" << h(p.key) << "</td><td>" << withError(p) << "</td><td>" << h(p.unit)
        << "</td>";
      if (!truth.empty()) {
        const double* t = findTrue(truth, name, p.key);
        o << "<td>" << (t != nullptr ? fmt(*t) : "&mdash;") << "</td>";
      }
      o << "</tr>\n";
    }
  }
  o << "</table>\n";
  for (const auto& e : truth) {
    bool fitted = false;
    for (const auto& fp : r.finalParams) {
      fitted = fitted || fp.first == e.effect;
    }
    if (!fitted) {
      o << "<p class=\"note\">True effect not in the final model: " << h(e.effect) << " (";
      for (std::size_t i = 0; i < e.params.size() && i < 4; ++i) {
        o << (i == 0 ? "" : ", ") << h(e.params[i].first) << " = " << fmt(e.params[i].second);
      }
      o << (e.params.size() > 4 ? ", &hellip;" : "") << ").</p>\n";
    }
  }
  if (!r.offsetsDeg.empty()) {
    Chart c;
    c.title = "Pulse offsets (" + r.offsetsEffect + "), relative to their mean";
    c.xLabel = "pulse index";
    c.yLabel = "offset (deg)";
    ChartSeries fit = series("fitted +- 1 s.e.", ChartSeries::Style::Points, kAfter);
    for (std::size_t k = 0; k < r.offsetsDeg.size(); ++k) {
      fit.x.push_back(static_cast<double>(k));
      fit.y.push_back(r.offsetsDeg[k]);
      fit.err.push_back(k < r.offsetErrDeg.size() ? r.offsetErrDeg[k] : -1.0);
    }
    c.series = {fit};
    int shift = 0;
    const std::vector<double> t =
        alignedTrueOffsets(truth, r.offsetsEffect, perPulseKeys(r, r.offsetsEffect), r.offsetsDeg, shift);
    if (!t.empty()) {
      ChartSeries tr = series("true", ChartSeries::Style::Line, kTrue);
      tr.dashed = true;
      for (std::size_t k = 0; k < t.size(); ++k) {
        tr.x.push_back(static_cast<double>(k));
        tr.y.push_back(t[k]);
      }
      c.series.push_back(tr);
    }
    o << renderSvg(c);
    if (!t.empty()) {
      o << "<p class=\"note\">The true offsets are shifted by " << shift
        << " pulses to line up with the fitted ones: the counts do not tell which pulse the simulator numbered "
           "0.</p>\n";
    }
  }
  o << "<p class=\"note\">Written by <code>rwtacho analyze --report</code>; the numbers are those of the terminal "
       "report and of <code>--json</code>.</p>\n";
  o << "<script>" << kScript << "</script>\n</body></html>\n";
  return o.str();
}

std::string writeHtmlReport(const AnalysisResult& r, const std::string& logName, const TrueEffects& truth,
                            const std::string& path) {
  io::AtomicFileWriter w(path);
  if (!w.error().empty()) {
    return w.error();
  }
  const std::string page = htmlReport(r, logName, truth);
  if (std::fwrite(page.data(), 1, page.size(), w.file()) != page.size()) {
    w.discard();
    return path + ": write failed (disk full?)";
  }
  return w.commit();
}

}  // namespace rwtacho::analysis
