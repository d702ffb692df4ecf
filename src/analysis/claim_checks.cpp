#include "claim_checks.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <sstream>
#include <vector>

#include "term_slots.hpp"

namespace rwtacho::analysis {

std::string structureFigure(const StructureTest& t) {
  std::ostringstream o;
  o.precision(3);
  o << "chi-square " << t.chi2 << " on " << t.dof << " dof, p = " << t.pValue;
  return o.str();
}

namespace {

/// The samples the tests see and the bins they sort them into: the wheel phase (the model's pulse
/// at the sample's end) and the time. The worst samples (by error) are left out of every test
/// (bin -1, kept 0), so a few unexplained counts that happen to share a bin do not contradict the
/// claim: a pattern is not a handful of glitches.
struct ClaimBins {
  std::vector<char> kept;
  std::vector<int> phase;
  std::vector<int> time;
};

ClaimBins claimBins(const Evaluation& ev, std::size_t n, int P) {
  ClaimBins b;
  b.phase.resize(n);
  b.time.resize(n);
  const auto timeBins = static_cast<std::size_t>(kClaimCheckTimeBins);
  for (std::size_t i = 0; i < n; ++i) {
    b.phase[i] = static_cast<int>(std::clamp<std::int64_t>(ev.pulseIndex[i], 0, P - 1));
    b.time[i] = static_cast<int>(std::min<std::size_t>(timeBins - 1, i * timeBins / std::max<std::size_t>(n, 1)));
  }
  b.kept.assign(n, 1);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t k = std::min<std::size_t>(kClaimCheckLeftOut, n);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                    [&](std::size_t a, std::size_t c) { return ev.nll[a] > ev.nll[c]; });
  for (std::size_t i = 0; i < k; ++i) {
    b.kept[order[i]] = 0;
    b.phase[order[i]] = -1;
    b.time[order[i]] = -1;
  }
  return b;
}

/// Random slips scatter; slips at a steady pace (a clock error adds one pulse every so many
/// samples) are too even for chance. Every slip counts here, the worst samples too: leaving
/// samples out makes gaps, and glitches only make slips less even, never more.
void checkSlipPace(const Evaluation& ev, std::ostringstream& o, std::vector<std::string>& failed) {
  const std::size_t n = ev.slip.size();
  std::vector<double> all(n);
  for (std::size_t i = 0; i < n; ++i) {
    all[i] = static_cast<double>(std::llabs(ev.slip[i]));
  }
  const StructureTest even = tooRegularTest("time", all, ev.expectedSlip);
  if (even.tested) {
    o << "; how evenly they fall in time (" << even.dof + 1 << " consecutive blocks, every slip counted): "
      << "chi-square " << even.chi2 << " on " << even.dof << " dof, P(this even or more | random) = " << even.pValue;
  }
  if (even.structured) {
    std::ostringstream t;
    t.precision(3);
    t << "the slips come at a steady pace, more evenly than random slips can (chi-square " << even.chi2 << " on "
      << even.dof << " dof, P(this even or more) = " << even.pValue
      << "): a deterministic process adds or drops them (e.g. a sampling clock off by a steady rate against "
         "the reference)";
    failed.push_back(t.str());
  }
}

/// A slip channel's claim: its slips on the most likely path are random in the wheel phase, in
/// each pulse's passes and in time. Returns the slips tested (the worst samples left out).
double checkSlips(const Evaluation& ev, const ClaimBins& b, int P, std::ostringstream& o,
                  std::vector<std::string>& failed) {
  const std::size_t n = b.kept.size();
  std::vector<double> seen(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    seen[i] = b.kept[i] ? static_cast<double>(std::llabs(ev.slip[i])) : 0.0;
    total += seen[i];
  }
  o << "checked against the log (the " << kClaimCheckLeftOut << " worst samples left out): the " << total
    << " slips on the most likely path";
  if (total < kClaimCheckLeastSlips) {
    o << " are too few to test where they fall";
    return total;
  }
  const StructureTest ph = countsByBinTest("wheel phase", seen, ev.expectedSlip, b.phase, P);
  const StructureTest tm = countsByBinTest("time", seen, ev.expectedSlip, b.time, kClaimCheckTimeBins);
  std::vector<double> expected = ev.expectedSlip;
  for (std::size_t i = 0; i < n; ++i) {
    expected[i] = b.kept[i] ? expected[i] : 0.0;
  }
  const PulseTieTest tie = pulseTieTest(seen, expected, ev.truePulses, ev.pathStart, P);
  o << " by wheel phase (pulse at the sample's end): " << (ph.tested ? structureFigure(ph) : std::string("not tested"));
  o << "; by time (" << kClaimCheckTimeBins
    << " bins): " << (tm.tested ? structureFigure(tm) : std::string("not tested"));
  if (tie.tested) {
    o << "; against the passes of each pulse: strongest pulse " << tie.pulse << ", z = " << tie.z
      << ", p = " << tie.pValue << " (x" << P << " pulses tested; exact Poisson tail x" << P << ": " << tie.exactP
      << "), ";
    if (tie.meanLow == 0.0 && tie.meanHigh > 0.0) {
      // no slips in the other samples: the ratio has no value
      o << tie.meanHigh << " slips per sample where pulse " << tie.pulse << " passes " << tie.passesHigh
        << " times or more, none elsewhere";
    } else {
      o << tie.rateRatio << " times as many slips per sample where pulse " << tie.pulse << " passes " << tie.passesHigh
        << " times or more as elsewhere";
    }
  }
  if (ph.structured) {
    failed.push_back("the slips are tied to the wheel phase (" + structureFigure(ph) + ")");
  }
  if (tie.tied) {
    std::ostringstream t;
    t.precision(3);
    t << "the slips follow pulse " << tie.pulse << " (z = " << tie.z << ", p = " << tie.pValue
      << ", exact Poisson tail " << tie.exactP << ")";
    failed.push_back(t.str());
  }
  if (tm.structured) {
    failed.push_back("their rate is not constant in time (" + structureFigure(tm) + ")");
  }
  checkSlipPace(ev, o, failed);
  return total;
}

/// Reported, not decisive: whether what is left has a spectral line. A right jitter model still
/// leaves lines near the counts' quantisation frequency (its predictive mean is not exact there),
/// so a line alone does not contradict the claim.
void describeLeftLines(const Observations& obs, const Evaluation& ev, std::ostringstream& o) {
  const int P = obs.pulsesPerRev;
  // a line at a multiple of P cycles/rev is the pulse grid (the counts' quantisation pattern,
  // which a slightly wrong predictive mean leaves), not a pattern of the wheel: not counted
  const Location left = locate(obs, ev);
  std::vector<SpectralLine> lines;
  // and only a line noise makes with probability below kStructurePValue counts
  for (const SpectralLine& l : left.lines) {
    if ((l.harmonic == 0 || l.harmonic % P != 0) && l.falseAlarm < kStructurePValue) {
      lines.push_back(l);
    }
  }
  const bool angle = lines.empty();
  for (const SpectralLine& l : left.angleLines) {
    if (l.falseAlarm < kStructurePValue) {
      lines.push_back(l);
    }
  }
  if (lines.empty()) {
    o << "; no spectral line in what is left (false alarm below " << kStructurePValue
      << "; lines at multiples of P cycles/rev, the pulse grid, are not counted)";
  } else {
    o << "; what is left has a spectral line (" << (angle ? "wheel angle error" : "count residual") << ", "
      << describeLine(lines.front(), angle, P) << "; not decisive on its own)";
  }
}

/// What a random effect leaves must be random too: the count residual neither follows one pulse
/// nor the wheel phase, and its spectra have no line (a deterministic pattern would). `slipTotal`:
/// the slips the slip tests saw, or < 0 when they did not run.
void checkResidual(const Observations& obs, const Evaluation& ev, const ClaimBins& b, const ClaimKind& kind,
                   double slipTotal, std::ostringstream& o, std::vector<std::string>& failed) {
  const std::size_t n = b.kept.size();
  const int P = obs.pulsesPerRev;
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = b.kept[i] ? static_cast<double>(obs.counts[i]) - ev.predicted[i] : 0.0;
  }
  const StructureTest ph = meanByBinTest("wheel phase", r, b.phase, P);
  const PulseTieTest tie = pulseTieTest(r, {}, ev.predictedPulses, ev.predictedStart, P);
  o << (o.str().empty() ? "checked against the log: " : "; ")
    << "the count residual left by wheel phase: " << (ph.tested ? structureFigure(ph) : std::string("not tested"));
  if (tie.tested) {
    o << "; against the passes of each pulse: strongest pulse " << tie.pulse << ", z = " << tie.z
      << ", p = " << tie.pValue << " (mean residual " << tie.meanHigh << " where it passes " << tie.passesHigh
      << " times or more, " << tie.meanLow << " elsewhere)";
  }
  // a slip channel's residual is mostly its slips: with fewer than kLeastExpectedPerBin per
  // pulse these tests' normal tails are far too thin (the slips' own tests above are exact or
  // gated for that); reported, not decisive
  const bool fewSlips = !kind.jitter && slipTotal >= 0.0 && slipTotal < kLeastExpectedPerBin * P;
  if (fewSlips) {
    o << " (not decisive: " << slipTotal << " slips are too few for the residual's tests, the slips' own "
      << "tests above decide)";
  }
  if (ph.structured && !fewSlips) {
    failed.push_back("the count residual left is tied to the wheel phase (" + structureFigure(ph) + ")");
  }
  if (tie.tied && !fewSlips) {
    std::ostringstream t;
    t.precision(3);
    t << "the count residual left follows pulse " << tie.pulse << " (z = " << tie.z << ", p = " << tie.pValue << ")";
    failed.push_back(t.str());
  }
  describeLeftLines(obs, ev, o);
}

/// A jitter's claim: the error it leaves above its own (nll less its entropy) is not tied to the
/// wheel phase and does not change over time, by more than kMaterialStructureNats.
void checkJitterError(Engine& eng, Evaluation& ev, const ClaimBins& b, std::ostringstream& o,
                      std::vector<std::string>& failed) {
  const std::size_t n = b.kept.size();
  if (ev.entropy.size() != n) {
    ev = eng.evaluate(true);
  }
  std::vector<double> x = ev.nll;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] -= ev.entropy[i];
  }
  const StructureTest ph = meanByBinTest("wheel phase", x, b.phase, eng.observations().pulsesPerRev);
  const StructureTest tm = meanByBinTest("time", x, b.time, kClaimCheckTimeBins);
  o << (o.str().empty() ? "checked against the log: " : "; ")
    << "the error left (less the model's own) by wheel phase: "
    << (ph.tested ? structureFigure(ph) : std::string("not tested"))
    << "; by time: " << (tm.tested ? structureFigure(tm) : std::string("not tested"));
  if (ph.structured && ph.structuredNats > kMaterialStructureNats) {
    failed.push_back("the error left is tied to the wheel phase (" + structureFigure(ph) + ")");
  }
  if (tm.structured && tm.structuredNats > kMaterialStructureNats) {
    failed.push_back("the error left changes over time (" + structureFigure(tm) + ")");
  }
}

}  // namespace

void checkClaims(Engine& eng, Evaluation& ev, Candidate& c) {
  const ClaimKind kind = claimKind(*eng.terms().back());
  if (!kind.slips && !kind.jitter) {
    return;
  }
  const Observations& obs = eng.observations();
  const std::size_t n = obs.size();
  std::ostringstream o;
  o.precision(3);
  std::vector<std::string> failed;
  const ClaimBins bins = claimBins(ev, n, obs.pulsesPerRev);
  double slipTotal = -1.0;  // the slips on the path, when a slip claim is tested
  if (kind.slips && ev.slip.size() == n) {
    slipTotal = checkSlips(ev, bins, obs.pulsesPerRev, o, failed);
  }
  checkResidual(obs, ev, bins, kind, slipTotal, o, failed);
  if (kind.jitter) {
    checkJitterError(eng, ev, bins, o, failed);
  }
  if (!failed.empty()) {
    c.contradicted = true;
    o << ". CONTRADICTED: the claim \"at random\" does not hold: ";
    for (std::size_t i = 0; i < failed.size(); ++i) {
      o << (i == 0 ? "" : "; ") << failed[i];
    }
    o << "; so " << c.effect << " is not accepted";
  } else {
    o << ": consistent with the claim";
  }
  c.claimCheck = o.str();
}

}  // namespace rwtacho::analysis
