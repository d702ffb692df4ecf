#include "rwtacho/analysis/report.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <signal.h>
#include <sstream>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rwtacho/io/atomic_file.hpp"
#include "rwtacho/io/json_writer.hpp"
#include "rwtacho/io/staged_dir.hpp"

namespace rwtacho::analysis {

namespace {

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) {
    return "nan";
  }
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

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
    s += (s.empty() ? "" : ", ") + p.key + "=" + fmt(p.value);
    if (p.uncertainty >= 0.0) {
      s += "+-" + fmt(p.uncertainty, 2);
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
    o << "    " << fmt(b.lo, 5) << " .. " << fmt(b.hi, 5) << " " << unit << ": " << fmt(b.meanError, 3) << "  ("
      << fmt(b.outside * 100.0, 3) << " %, " << b.samples << " samples)\n";
  }
}

void worstText(std::ostringstream& o, const Location& l) {
  if (!l.concentrated) {
    return;
  }
  o << "  worst samples (time, logged count, predicted count, error):\n";
  for (const WorstSample& w : l.worst) {
    o << "    t = " << fmt(w.t, 7) << " s: logged " << w.count << ", predicted " << fmt(w.predicted, 4) << ", "
      << fmt(w.error, 3) << " nats\n";
  }
}

void locateText(std::ostringstream& o, const Location& l, bool failure, int pulsesPerRev) {
  o << "  " << l.summary << "\n";
  if (!failure) {
    return;
  }
  o << "  tests against \"no structure\" (the error less the model's own expected error, by bin; structure at p < "
    << fmt(kStructurePValue) << "):\n";
  for (const StructureTest& t : l.tests) {
    o << "    " << t.breakdown << ": ";
    if (!t.tested) {
      o << "one value only, not tested\n";
    } else {
      o << "chi-square " << fmt(t.chi2, 4) << " on " << t.dof << " dof, p = " << fmt(t.pValue, 2)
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
      o << " (at " << fmt(l.pulseAngleDeg[k], 4) << " deg)";
    }
    o << ": " << fmt(b.meanError, 3) << "  (" << fmt(b.outside * 100.0, 3) << " %, " << b.samples << " samples)\n";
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

void writeBins(JsonWriter& w, const std::vector<Bin>& bins) {
  w.beginArray(Layout::Compact);
  for (const Bin& b : bins) {
    w.beginObject(Layout::Compact);
    w.memberNumber("lo", b.lo);
    w.memberNumber("hi", b.hi);
    w.memberNumber("error", b.meanError);
    w.memberNumber("outside", b.outside);
    w.memberInteger("samples", static_cast<std::int64_t>(b.samples));
    w.endObject();
  }
  w.endArray();
}

void writeLines(JsonWriter& w, const std::vector<SpectralLine>& v) {
  w.beginArray(Layout::Compact);
  for (const SpectralLine& x : v) {
    w.beginObject(Layout::Compact);
    w.memberNumber("cycles_per_sample", x.cyclesPerSample);
    w.memberNumber("hz", x.hz);
    w.memberNumber("per_revolution", x.perRevolution);
    w.memberNumber("relative_power", x.power);
    w.memberNumber("above_background", x.aboveBackground);
    w.memberNumber("false_alarm", x.falseAlarm);
    w.memberInteger("harmonic", x.harmonic);
    w.memberBool("aliased", x.aliased);
    w.endObject();
  }
  w.endArray();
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
  w.beginArray(Layout::Compact);
  for (const StructureTest& t : l.tests) {
    w.beginObject(Layout::Compact);
    w.member("breakdown", t.breakdown);
    w.memberBool("tested", t.tested);
    w.memberNumber("chi2", t.chi2);
    w.memberInteger("dof", t.dof);
    w.memberNumber("p_value", t.pValue);
    w.memberBool("structured", t.structured);
    w.memberNumber("structured_nats", t.structuredNats);
    w.memberInteger("worst_bin", t.worstBin);
    w.endObject();
  }
  w.endArray();
  w.key("worst_samples");
  w.beginArray(Layout::Compact);
  for (const WorstSample& s : l.worst) {
    w.beginObject(Layout::Compact);
    w.memberInteger("index", static_cast<std::int64_t>(s.index));
    w.memberNumber("t", s.t);
    w.memberInteger("count", s.count);
    w.memberNumber("predicted", s.predicted);
    w.memberNumber("error", s.error);
    w.endObject();
  }
  w.endArray();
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

/// The forked child's part of runGnuplot: never returns. It dies with its parent: a run killed
/// while plotting (SIGKILL, or SIGINT/SIGTERM after the cleanup) leaves no gnuplot behind, writing
/// into the staging directory that the next run or the cleanup removes.
[[noreturn]] void execGnuplot(const std::string& dir, const std::string& script, int out[2], pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) {  // the parent died before the prctl
    ::_exit(125);
  }
  ::dup2(out[1], STDOUT_FILENO);
  ::dup2(out[1], STDERR_FILENO);
  ::close(out[0]);
  ::close(out[1]);
  if (::chdir(dir.c_str()) != 0) {
    ::_exit(126);
  }
  ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
  ::_exit(127);
}

/// Runs gnuplot on `script` (a file name) inside `dir`, without a shell: no character of either
/// is ever interpreted. gnuplot's output goes to stderr. Returns its exit status, or -1.
int runGnuplot(const std::string& dir, const std::string& script) {
  int out[2];
  if (::pipe(out) != 0) {
    return -1;
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(out[0]);
    ::close(out[1]);
    return -1;
  }
  if (pid == 0) {
    execGnuplot(dir, script, out, parent);
  }
  ::close(out[1]);
  char buf[256];
  std::string output;
  for (;;) {
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(out[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) {
      return -1;
    }
  }
  if (!output.empty()) {
    std::fprintf(stderr, "%s", output.c_str());
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// A PNG ends with its IEND chunk (length 0, "IEND", CRC AE 42 60 82): a truncated one does not.
bool pngComplete(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return false;
  }
  unsigned char tail[12] = {};
  const bool ok = std::fseek(f, -12, SEEK_END) == 0 && std::fread(tail, 1, 12, f) == 12;
  std::fclose(f);
  static const unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  return ok && std::memcmp(tail, kIend, 12) == 0;
}

bool haveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

}  // namespace

std::string textReport(const AnalysisResult& r, const std::string& logName) {
  std::ostringstream o;
  o << "rwtacho analyze: " << logName << "\n";
  o << "  " << r.samples << " samples, P = " << r.pulsesPerRev << " pulses/rev, Ts = " << fmt(r.tsSec) << " s, "
    << (r.hasRef ? "with ref_rpm (the model predicts from it)" : "no ref_rpm (the model fits the speed)") << "\n";
  o << "  error metric: mean negative log-likelihood of the counts, nats per sample (lower is better; 0 = every "
       "count predicted with certainty)\n";
  if (!r.refNote.empty()) {
    o << "  note: " << r.refNote << "\n";
  }
  if (r.rerun.ran) {
    o << "  note: a second diagnosis ran without ref_rpm: " << r.rerun.reason << ".\n";
    o << "    shown below: the run " << (r.rerun.adopted ? "without" : "with") << " ref_rpm; the other run ("
      << r.rerun.otherRef << ") gave model " << modelName(r.rerun.otherModel) << ", error " << fmt(r.rerun.otherError)
      << " nats/sample: " << r.rerun.otherVerdict << "\n";
  }
  o << "\n";

  o << "COMPARE  model: " << modelName(r.model) << "\n";
  o << "  error " << fmt(r.initial.meanNll) << " nats/sample   noise floor " << fmt(r.initial.noiseFloor)
    << "   samples outside the predicted set: " << fmt(r.initial.outsideFraction * 100.0, 3) << " %\n";
  if (!r.initialParams.empty()) {
    o << "  fitted: " << paramsText(r.initialParams) << "\n";
  }
  const SpeedCheck& s = r.speed;
  o << "  speed from each count (w_M) against " << (s.againstReference ? "ref_rpm" : "the fitted speed") << ": mean "
    << fmt(s.meanErrorRpm) << " rpm, rms " << fmt(s.rmsErrorRpm) << " rpm, max |err| " << fmt(s.maxAbsErrorRpm)
    << " rpm\n";
  o << "    within eq 12 (+-w_M,1CNT = " << fmt(s.oneCountRpm) << " rpm): " << fmt(s.withinEq12 * 100.0, 5)
    << " %;  eq 21 (+-3 w_M,1CNT): " << fmt(s.withinEq21 * 100.0, 5)
    << " %;  eq 30 (+-(w_M,1CNT + w_e), w_e = " << fmt(s.misplacementRpm)
    << " rpm for theta_e = " << fmt(s.thetaEDeg, 3) << " deg): " << fmt(s.withinEq30 * 100.0, 5) << " %\n\n";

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
      o << "  step " << (i + 1) << ": model " << modelName(st.model) << ", error " << fmt(st.errorBefore) << "\n";
      for (const Candidate& c : st.candidates) {
        o << "    " << (c.accepted ? "* " : "  ") << c.effect << ": error " << fmt(c.error) << ", delta BIC "
          << fmt(c.deltaBic, 5) << " (+" << c.extraDof << " params)";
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
        o << "    added " << st.added << ": error " << fmt(st.errorBefore) << " -> " << fmt(st.errorAfter)
          << " nats/sample (noise floor " << fmt(st.noiseFloorAfter) << "), outside "
          << fmt(st.outsideBefore * 100.0, 3) << " % -> " << fmt(st.outsideAfter * 100.0, 3) << " %\n";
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
    o << " " << fmt(r.initial.meanNll);
    for (const Step& st : r.steps) {
      if (!st.added.empty()) {
        o << " -> " << fmt(st.errorAfter) << " (+" << st.added << ")";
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
        o << (k % 6 == 0 ? "\n    " : "  ") << "d" << k << "=" << fmt(r.offsetsDeg[k], 3);
        if (r.offsetErrDeg[k] >= 0.0) {
          o << "+-" << fmt(r.offsetErrDeg[k], 2);
        }
      }
      o << "\n";
    }
    o << "\n";
  }
  o << "VERDICT  " << r.verdict << "\n";
  return o.str();
}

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

std::string writePlots(const AnalysisResult& r, const std::string& dir, std::vector<std::string>& written) {
  written.clear();
  if (!haveGnuplot()) {
    return "plots need gnuplot, which is not installed (apt-get install gnuplot-nox)";
  }
  // Everything is written into a staging directory inside `dir` and moved in only when complete:
  // a kill or a full disk leaves the plots already there as they were (io/staged_dir.hpp).
  io::StagedDirectory staged(dir);
  if (!staged.error().empty()) {
    return staged.error();
  }
  auto open = [&](const std::string& name) { return io::StagedDirectory::File(staged, name); };
  int stepRows = 1;
  // data
  {
    auto f = open("counts.dat");
    const std::size_t n = std::min<std::size_t>(r.t.size(), 300);
    for (std::size_t i = 0; i < n; ++i) {
      f << r.t[i] << " " << r.counts[i] << " " << r.predictedInitial[i] << " " << r.predictedFinal[i] << "\n";
    }
  }
  // a bin without samples has no error to draw: NaN, which gnuplot leaves out (not a zero)
  auto binError = [](const std::vector<Bin>& bins, std::size_t i) {
    return i < bins.size() && bins[i].samples > 0 ? fmt(bins[i].meanError, 8) : std::string("NaN");
  };
  {
    auto f = open("error_time.dat");
    for (std::size_t i = 0; i < r.where.byTime.size(); ++i) {
      const Bin& a = r.where.byTime[i];
      f << 0.5 * (a.lo + a.hi) << " " << binError(r.where.byTime, i) << " " << binError(r.whereFinal.byTime, i) << "\n";
    }
  }
  {
    auto f = open("error_phase.dat");
    for (std::size_t i = 0; i < r.where.byPulse.size(); ++i) {
      f << i << " " << binError(r.where.byPulse, i) << " " << binError(r.whereFinal.byPulse, i) << "\n";
    }
  }
  {
    auto f = open("error_phirem.dat");
    for (std::size_t i = 0; i < r.where.byPhiRem.size(); ++i) {
      const Bin& a = r.where.byPhiRem[i];
      f << 0.5 * (a.lo + a.hi) << " " << binError(r.where.byPhiRem, i) << " " << binError(r.whereFinal.byPhiRem, i)
        << "\n";
    }
  }
  const bool haveFinal = !r.whereFinal.spectrumPower.empty();
  {
    // power over the background, the same normalisation the text's lines are judged by
    auto f = open("spectrum.dat");
    for (std::size_t i = 0; i < r.where.spectrumPower.size(); ++i) {
      f << r.where.spectrumCyclesPerRev[i] << " " << r.where.spectrumPower[i];
      if (haveFinal) {
        f << " "
          << (i < r.whereFinal.spectrumPower.size() ? fmt(r.whereFinal.spectrumPower[i], 8) : std::string("NaN"));
      }
      f << "\n";
    }
  }
  {
    // the lines the text reports, labelled as in the text (before, and after when there is an after)
    auto f = open("spectrum_lines.dat");
    for (const SpectralLine& l : r.where.lines) {
      f << l.perRevolution << " " << l.aboveBackground << " \"" << fmt(l.perRevolution, 4)
        << (l.harmonic > 0 ? (l.aliased ? " (alias of " : " (") + std::to_string(l.harmonic) + "x rev)"
                           : std::string(""))
        << "\"\n";
    }
  }
  {
    auto f = open("steps.dat");
    f << "0 \"paper" << (r.model.empty() ? "" : "+user") << "\" " << r.initial.meanNll << " "
      << std::max(0.0, r.initial.noiseFloor) << "\n";
    int k = 1;
    stepRows = 1;
    for (const Step& s : r.steps) {
      if (!s.added.empty()) {
        f << k++ << " \"+" << s.added << "\" " << s.errorAfter << " " << std::max(0.0, s.noiseFloorAfter) << "\n";
        ++stepRows;
      }
    }
  }
  {
    auto f = open("speed.dat");
    const std::size_t n = r.t.size();
    const double w1 = r.speed.oneCountRpm;
    for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 4000)) {
      const double wM = 60.0 * r.counts[i] / (r.pulsesPerRev * r.tsSec);
      f << r.t[i] << " " << wM - r.speedRpmFinal[i] << " " << w1 << " " << w1 + r.speed.misplacementRpm << "\n";
    }
  }
  if (!r.offsetsDeg.empty()) {
    auto f = open("offsets.dat");
    for (std::size_t k = 0; k < r.offsetsDeg.size(); ++k) {
      f << k << " " << r.offsetsDeg[k] << " " << std::max(0.0, r.offsetErrDeg[k]) << "\n";
    }
  }
  // script
  const std::string gp = dir + "/plots.gp";
  {
    auto g = open("plots.gp");
    g << "# gnuplot script written by rwtacho analyze; run: gnuplot plots.gp (in this directory)\n";
    g << "set terminal pngcairo size 1000,600 font 'sans,10'\nset grid\nset key outside right top\n";
    g << "set output 'counts.png'\nset title 'Counts: logged and predicted (first samples)'\n"
         "set xlabel 't (s)'\nset ylabel 'count'\n"
         "plot 'counts.dat' u 1:2 w p pt 7 ps 0.6 t 'logged', '' u 1:3 w steps lw 1 t 'model before', "
         "'' u 1:4 w steps lw 1 dt 2 t 'model after'\n";
    // errors are >= 0: the y axis starts at 0 (one populated bin, e.g. phi_rem at one speed, would
    // otherwise be an empty y range)
    g << "set yrange [0:*]\n";
    g << "set output 'error_time.png'\nset title 'Error by time'\nset xlabel 't (s)'\n"
         "set ylabel 'mean -log p per sample (nats)'\nset style fill solid 0.5\n"
         "plot 'error_time.dat' u 1:2 w lp t 'before', '' u 1:3 w lp t 'after'\n";
    g << "set output 'error_phase.png'\nset title 'Error by wheel phase (pulse index)'\nset xlabel 'pulse index'\n"
         "set boxwidth 0.4\nplot 'error_phase.dat' u ($1-0.2):2 w boxes t 'before', '' u ($1+0.2):3 w boxes t "
         "'after'\n";
    g << "set output 'error_phirem.png'\nset title 'Error by phi_{rem} (Fig. 8: anomalies near 0 and 360/P)'\n"
         "set xlabel 'phi_{rem} (deg)'\nset boxwidth 0.8 relative\n"
         "plot 'error_phirem.dat' u 1:2 w lp t 'before', '' u 1:3 w lp t 'after'\n";
    const double threshold = std::log(std::max(1.0, 0.5 * static_cast<double>(r.samples)) / 0.01);
    g << "set autoscale y\n";
    g << "set output 'spectrum.png'\nset title 'Spectrum of the count residual over its background (lines: as in the "
         "text)'\n"
         "set xlabel 'cycles per revolution'\nset ylabel 'power / background'\nset logscale y\n"
         "plot 'spectrum.dat' u 1:($2+1e-6) w l t 'before'"
      << (haveFinal ? ", '' u 1:($3+1e-6) w l t 'after'" : "") << ", " << threshold
      << " w l dt 2 lc rgb 'gray40' t 'line threshold (false alarm 0.01)'"
      << (r.where.lines.empty() ? std::string("")
                                : ", 'spectrum_lines.dat' u 1:2 w p pt 6 ps 1.5 lc rgb 'red' t 'lines in the text', "
                                  "'' u 1:2:3 w labels left offset 1,0.5 noenhanced t ''")
      << "\nunset logscale y\n";
    g << "set output 'error_steps.png'\nset title 'The analysis loop: error at each step'\nset xlabel ''\n"
         "set ylabel 'error (nats/sample)'\nset style fill solid 0.6\nset boxwidth 0.5\n"
         "set xrange [-0.5:"
      << stepRows - 0.5
      << "]\nset xtics noenhanced\n"
         "plot 'steps.dat' u 1:3:xtic(2) w boxes t 'error', '' u 1:4 w lp pt 7 t 'noise floor'\n"
         "set xtics enhanced\nset autoscale x\n";
    g << "set output 'speed_error.png'\nset title 'Speed from each count minus the model speed, with the paper "
         "bounds'\n"
         "set xlabel 't (s)'\nset ylabel 'rpm'\nunset xtics\nset xtics\n"
         "plot 'speed.dat' u 1:2 w p pt 7 ps 0.3 t 'w_M - w', '' u 1:3 w l t 'eq 12 +w_{M,1CNT}', '' u 1:(-$3) w l lc "
         "2 t '', "
         "'' u 1:4 w l dt 2 t 'eq 30 +(w_{M,1CNT}+w_e)', '' u 1:(-$4) w l dt 2 lc 3 t ''\n";
    if (!r.offsetsDeg.empty()) {
      g << "set output 'offsets.png'\nset title 'Fitted pulse offsets (nonuniformity)'\nset xlabel 'pulse index'\n"
           "set ylabel 'offset (deg)'\nplot 'offsets.dat' u 1:2:3 w yerrorbars pt 7 t 'd_k +- 1 s.e.'\n";
    }
  }
  if (!staged.error().empty()) {
    return staged.error();
  }
  if (runGnuplot(staged.staging(), "plots.gp") != 0) {
    return "gnuplot failed on " + gp + "; the files in " + dir + " are unchanged";
  }
  std::vector<std::string> pngs;
  for (const char* name : {"counts.png", "error_time.png", "error_phase.png", "error_phirem.png", "spectrum.png",
                           "error_steps.png", "speed_error.png", "offsets.png"}) {
    struct stat s {};
    if (::stat((staged.staging() + "/" + name).c_str(), &s) == 0) {
      // gnuplot reports no error when the disk fills up under it: check each PNG is whole
      if (!pngComplete(staged.staging() + "/" + name)) {
        return dir + "/" + name + ": gnuplot wrote an incomplete PNG (disk full?); the files in " + dir +
               " are unchanged";
      }
      staged.adopt(name);
      pngs.push_back(dir + "/" + name);
    }
  }
  const std::string err = staged.commit();
  if (!err.empty()) {
    return err;
  }
  written = pngs;
  return "";
}

}  // namespace rwtacho::analysis
