// The parsed count log as the analysis' observations.
#include "rwtacho/analysis/log_observations.hpp"

namespace rwtacho::analysis {

Observations observationsFromLog(const io::CountLog& log, int pulsesPerRev, double tsSec, bool withRef) {
  Observations o;
  o.pulsesPerRev = pulsesPerRev;
  o.tsSec = tsSec;
  o.t = log.t;
  o.counts = log.count;
  if (withRef && log.hasRef()) {
    o.refRpm = log.refRpm;
  }
  return o;
}

std::string observationsFromLog(const io::CountLog& log, Observations& out) {
  out = Observations{};
  if (!log.pulsesPerRev) {
    return "the log has no '# pulses_per_rev: P' line";
  }
  if (!log.tsSec) {
    return "the log has no '# ts: S' line";
  }
  out = observationsFromLog(log, *log.pulsesPerRev, *log.tsSec);
  return "";
}

}  // namespace rwtacho::analysis
