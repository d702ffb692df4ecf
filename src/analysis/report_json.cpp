// The analysis JSON file (report.hpp's writeJson): every figure of the result, written whole or
// not at all.
#include <cmath>
#include <sstream>

#include "rwtacho/analysis/report.hpp"
#include "rwtacho/io/atomic_file.hpp"
#include "rwtacho/io/json_writer.hpp"

namespace rwtacho::analysis {

namespace {

using io::JsonWriter;
using Layout = JsonWriter::Layout;

void writeNames(JsonWriter& w, const std::vector<std::string>& v) {
  w.beginArray(Layout::Compact);
  w.string("paper");
  for (const auto& x : v) {
    w.string(x);
  }
  w.endArray();
}

/// The members "params", "uncertainty" and "units" of the current object, each a compact object.
void writeParams(JsonWriter& w, const std::vector<effects::FittedParam>& ps) {
  w.key("params");
  w.beginObject(Layout::Compact);
  for (const auto& p : ps) {
    w.memberNumber(p.key, p.value);
  }
  w.endObject();
  w.key("uncertainty");
  w.beginObject(Layout::Compact);
  for (const auto& p : ps) {
    w.key(p.key);
    if (p.uncertainty >= 0.0) {
      w.number(p.uncertainty);
    } else {
      w.null();
    }
  }
  w.endObject();
  w.key("units");
  w.beginObject(Layout::Compact);
  for (const auto& p : ps) {
    w.member(p.key, p.unit);
  }
  w.endObject();
}

/// A compact array of compact objects, one an element of v, whose members `members(x)` writes.
template <typename T, typename Members>
void writeObjects(JsonWriter& w, const std::vector<T>& v, Members members) {
  w.beginArray(Layout::Compact);
  for (const T& x : v) {
    w.beginObject(Layout::Compact);
    members(x);
    w.endObject();
  }
  w.endArray();
}

void writeBins(JsonWriter& w, const std::vector<Bin>& bins) {
  writeObjects(w, bins, [&](const Bin& b) {
    w.memberNumber("lo", b.lo);
    w.memberNumber("hi", b.hi);
    w.memberNumber("error", b.meanError);
    w.memberNumber("outside", b.outside);
    w.memberInteger("samples", static_cast<std::int64_t>(b.samples));
  });
}

void writeLines(JsonWriter& w, const std::vector<SpectralLine>& v) {
  writeObjects(w, v, [&](const SpectralLine& x) {
    w.memberNumber("cycles_per_sample", x.cyclesPerSample);
    w.memberNumber("hz", x.hz);
    w.memberNumber("per_revolution", x.perRevolution);
    w.memberNumber("relative_power", x.power);
    w.memberNumber("above_background", x.aboveBackground);
    w.memberNumber("false_alarm", x.falseAlarm);
    w.memberInteger("harmonic", x.harmonic);
    w.memberBool("aliased", x.aliased);
  });
}

void writeLocation(JsonWriter& w, const Location& l) {
  w.beginObject(Layout::Compact);
  w.member("summary", l.summary);
  w.key("by_time_s");
  writeBins(w, l.byTime);
  w.key("by_speed_rpm");
  writeBins(w, l.bySpeed);
  w.key("by_pulse");
  writeBins(w, l.byPulse);
  w.key("by_phi_rem_deg");
  writeBins(w, l.byPhiRem);
  w.key("spectral_lines");
  writeLines(w, l.lines);
  w.key("angle_error_lines");
  writeLines(w, l.angleLines);
  w.key("tests");
  writeObjects(w, l.tests, [&](const StructureTest& t) {
    w.member("breakdown", t.breakdown);
    w.memberBool("tested", t.tested);
    w.memberNumber("chi2", t.chi2);
    w.memberInteger("dof", t.dof);
    w.memberNumber("p_value", t.pValue);
    w.memberBool("structured", t.structured);
    w.memberNumber("structured_nats", t.structuredNats);
    w.memberInteger("worst_bin", t.worstBin);
  });
  w.key("worst_samples");
  writeObjects(w, l.worst, [&](const WorstSample& s) {
    w.memberInteger("index", static_cast<std::int64_t>(s.index));
    w.memberNumber("t", s.t);
    w.memberInteger("count", s.count);
    w.memberNumber("predicted", s.predicted);
    w.memberNumber("error", s.error);
  });
  w.memberNumber("worst_share", l.worstShare);
  w.memberBool("concentrated", l.concentrated);
  w.key("pulse_angle_deg");
  w.beginArray(Layout::Compact);
  for (double a : l.pulseAngleDeg) {
    w.number(a);
  }
  w.endArray();
  w.key("pulse_tie");
  w.beginObject(Layout::Compact);
  w.memberBool("tested", l.pulseTie.tested);
  w.memberInteger("pulse", l.pulseTie.pulse);
  w.memberNumber("z", l.pulseTie.z);
  w.memberNumber("p_value", l.pulseTie.pValue);
  w.memberBool("tied", l.pulseTie.tied);
  w.endObject();
  w.endObject();
}

}  // namespace

std::string writeJson(const AnalysisResult& r, const std::string& logName, const std::string& path) {
  JsonWriter w;
  w.beginObject(Layout::Lines);
  w.member("tool", "rwtacho analyze");
  w.member("log", logName);
  w.memberInteger("samples", static_cast<std::int64_t>(r.samples));
  w.memberInteger("pulses_per_rev", r.pulsesPerRev);
  w.memberNumber("ts", r.tsSec);
  w.memberBool("has_ref", r.refInLog);
  w.memberBool("ref_used", r.hasRef);
  w.member("ref_note", r.refNote);
  w.key("ref_rerun");
  w.beginObject(Layout::Inline);
  w.memberBool("ran", r.rerun.ran);
  w.memberBool("adopted", r.rerun.adopted);
  w.member("reason", r.rerun.reason);
  w.member("other_run", r.rerun.otherRef);
  w.key("other_model");
  writeNames(w, r.rerun.otherModel);
  w.memberNumber("other_error", r.rerun.otherError);
  w.member("other_verdict", r.rerun.otherVerdict);
  w.endObject();
  w.member("error_metric", "mean negative log-likelihood of the counts, nats per sample");
  w.key("model");
  writeNames(w, r.model);
  w.memberNumber("error_before", r.initial.meanNll);
  w.memberNumber("noise_floor_before", r.initial.noiseFloor);
  w.memberNumber("outside_fraction_before", r.initial.outsideFraction);
  w.memberNumber("error_after", r.steps.empty() ? r.initial.meanNll : r.errorAfter);
  w.memberBool("failure", r.failure);
  w.memberBool("explained", r.explained);
  w.key("missing_effect");
  if (r.missingEffect.empty()) {
    w.null();
  } else {
    w.string(r.missingEffect);
  }
  w.member("verdict", r.verdict);
  w.key("diagnosis");
  w.beginArray(Layout::Lines);
  if (!r.steps.empty()) {
    w.endOnItsOwnLine();  // the contract's layout, also when the first step had no candidate
    for (const Candidate& c : r.steps.front().candidates) {
      w.beginObject(Layout::Inline);
      w.member("effect", c.effect);
      w.memberNumber("error", c.error);
      w.memberNumber("delta_bic", c.deltaBic);
      w.memberInteger("extra_params", c.extraDof);
      w.memberBool("accepted", c.accepted);
      w.beginSplice(Layout::Compact);
      writeParams(w, c.params);
      w.endSplice();
      w.member("evidence", c.evidence);
      w.member("claim_check", c.claimCheck);
      w.memberBool("contradicted", c.contradicted);
      w.endObject();
    }
  }
  w.endArray();
  w.key("steps");
  w.beginArray(Layout::Lines);
  for (const Step& st : r.steps) {
    w.beginObject(Layout::Inline);
    w.key("model");
    writeNames(w, st.model);
    w.memberNumber("error_before", st.errorBefore);
    w.key("added");
    if (st.added.empty()) {
      w.null();
    } else {
      w.string(st.added);
    }
    w.key("best_candidate");
    if (st.candidates.empty()) {
      w.null();
    } else {
      w.string(st.candidates.front().effect);
    }
    w.memberNumber("error_after", st.errorAfter);
    w.memberNumber("noise_floor_after", st.noiseFloorAfter);
    w.memberNumber("outside_before", st.outsideBefore);
    w.memberNumber("outside_after", st.outsideAfter);
    w.member("note", st.note);
    w.key("aliased_with");
    writeNames(w, st.aliases);
    w.endObject();
  }
  w.endArray();
  w.key("final_model");
  writeNames(w, r.finalModel);
  w.memberNumber("final_error", r.final.meanNll);
  w.memberNumber("final_noise_floor", r.final.noiseFloor);
  w.memberNumber("final_outside_fraction", r.final.outsideFraction);
  w.key("final_params");
  w.beginObject(Layout::Inline);
  for (const auto& [name, params] : r.finalParams) {
    w.key(name);
    w.beginObject(Layout::Compact);
    writeParams(w, params);
    w.endObject();
  }
  w.endObject();
  const SpeedCheck& s = r.speed;
  w.key("speed_error");
  w.beginObject(Layout::Inline);
  w.member("against", s.againstReference ? "ref_rpm" : "fitted_speed");
  w.memberNumber("mean_rpm", s.meanErrorRpm);
  w.memberNumber("rms_rpm", s.rmsErrorRpm);
  w.memberNumber("max_abs_rpm", s.maxAbsErrorRpm);
  w.memberNumber("one_count_rpm", s.oneCountRpm);
  w.memberNumber("w_e_rpm", s.misplacementRpm);
  w.memberNumber("theta_e_deg", s.thetaEDeg);
  w.memberNumber("within_eq12", s.withinEq12);
  w.memberNumber("within_eq21", s.withinEq21);
  w.memberNumber("within_eq30", s.withinEq30);
  w.endObject();
  w.key("locate");
  writeLocation(w, r.where);
  w.key("locate_final");
  writeLocation(w, r.whereFinal);
  w.endObject();
  // complete or not at all, and never a fixed temporary name two runs could share (io/atomic_file.hpp)
  io::AtomicFileWriter f(path);
  if (!f.error().empty()) {
    return f.error();
  }
  const std::string text = w.text() + "\n";
  if (std::fwrite(text.data(), 1, text.size(), f.file()) != text.size()) {
    f.discard();
    return path + ": write failed (disk full?); the existing file is unchanged";
  }
  return f.commit();
}

}  // namespace rwtacho::analysis
